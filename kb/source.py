"""Reading one lexicon file: YAML nodes to ``Word`` models, with a diagnostic for every slip.

The nodes come from the strict reader every user-written file goes through
(``groundwork.yamlread``): positions on every node, tags, anchors and aliases refused, nesting
bounded, syntax errors placed on the line of the mistake and the rest of the file still read.
Nothing is constructed by YAML's own rules: every scalar is the text it is, so a word named
``NO`` or ``ON`` stays a word, never a boolean, and a key given twice is caught here.
"""

from __future__ import annotations

import re
import sys
from bisect import bisect_right
from collections.abc import Iterator
from contextlib import nullcontext
from dataclasses import dataclass, field, replace
from pathlib import Path

from pydantic import ValidationError

from groundwork.errors import InputError
from groundwork.files import read_bytes
from groundwork.suggest import closest
from groundwork.yamlread import (
    Kind,
    Mapping,
    Node,
    Problem,
    Refused,
    Scalar,
    Seq,
    decode,
    duplicate,
    fields,
    parse_lines,
    shape,
    unknown_key,
)
from kb.description import DescriptionReader, name_hint
from kb.diagnostics import Diagnostic, Note
from kb.file_format import LexiconFile, PrimitiveEntry, WordEntry, keys
from kb.model import NAME_RE, WORDS, Position, Source, Word, WordKind
from kb.performance import Phases

TOP_KEYS = keys(LexiconFile)
SECTIONS = ("primitives", "words")
PRIMITIVE_KEYS = keys(PrimitiveEntry)
WORD_KEYS = keys(WordEntry)
assert set(SECTIONS) <= set(TOP_KEYS)

MAX_WORDS = 1_000_000
"""The most entries of one section, or words of one description, a lexicon file may hold
(``kb validate --max-words``): reading costs about 650 bytes of memory and 10 µs a word, so
the file is refused (E014) when it holds more, before the rest of it is built.
(benchmarks/bench_kb.py --huge 60)"""

ROWS_PER_BATCH = 1024
"""Words validated into models in one call: few enough that their field dicts (about 700 KB)
stay in a core's cache between being made and being validated."""

MAX_FILE_BYTES = 64 * 2**20
"""A lexicon file larger than this is refused before it is read (a 100,000-word lexicon is
6.5 MB; reading takes about 30 times the file's size in memory)."""

CODE_OF_KIND = {
    Kind.SYNTAX: "E001",
    Kind.ENCODING: "E014",
    Kind.TYPE: "E002",
    Kind.UNKNOWN_KEY: "E003",
    Kind.DUPLICATE: "E007",
    Kind.FEATURE: "E017",
    Kind.LIMIT: "E014",
    Kind.MISSING: "E012",
    Kind.VALUE: "E002",
}
"""The lexicon's diagnostic code for each kind of problem the YAML reader finds."""

_DEFINED, _PRIMITIVE = WordKind.DEFINED, WordKind.PRIMITIVE  # enum lookups are slow in a hot loop
_SHORT_FORMS = {
    "primitives": "PUSH: push   (or PUSH: {motor: push, gloss: ...})",
    "words": "KEEP: GRASP and STOP   (or KEEP: {is: [GRASP, STOP], gloss: ...})",
}


@dataclass
class Section:
    """Where the entries of one block section (``words:`` one entry a line) are written."""

    name: str
    """The section read: 'primitives' or 'words'."""
    column: int
    """The column of its entries' names."""
    lines: list[int]
    """The line of each entry's name, in order."""
    names: list[str | None]
    """The name each entry declares (None: a key that declares none, as ``<<``)."""
    end: int
    """The first line after the section: the next top-level key's, or one past the last."""


@dataclass
class Outline:
    """Where a file's entries are, so that an edit can be re-read entry by entry
    (``kb.reread``); kept only when asked for, and only for a file read without a syntax error
    whose every section is a block one."""

    line_count: int
    """Lines of the text (``text.split("\\n")``)."""
    sections: list[Section]
    """The block sections in the order read."""


@dataclass
class ParsedFile:
    """What one file gave: its words in order, the names it tried to declare, and its problems."""

    source: Source
    words: list[Word] = field(default_factory=list)
    declared: dict[str, WordKind] = field(default_factory=dict)
    """Every name the file declares, including those whose entry had an error."""
    diagnostics: list[Diagnostic] = field(default_factory=list)
    outline: Outline | None = None
    """Where its entries are (``parse_text(..., outline=True)``), None if not kept."""


def parse_file(
    path: Path | None,
    shown_as: str | None = None,
    phases: Phases | None = None,
    *,
    max_bytes: int = MAX_FILE_BYTES,
    max_words: int = MAX_WORDS,
) -> ParsedFile:
    """Parse one lexicon file (standard input when ``path`` is None); ``shown_as`` is the path
    printed in diagnostics."""
    shown = shown_as or str(path)
    try:
        with phases("read") if phases else nullcontext():
            data = read_bytes(path, limit=max_bytes) if path is not None else _stdin(max_bytes)
    except InputError as error:
        return _unreadable(shown, error.problem)
    text, problems = decode(data)
    del data  # not held while the text is parsed: the file's size less at the peak
    if text is None:
        parsed = ParsedFile(Source(path=shown))
        parsed.diagnostics.extend(_diagnostic(shown, problem) for problem in problems)
        return parsed
    return parse_text(text, shown, phases, max_words=max_words)


def _stdin(max_bytes: int) -> bytes:
    if sys.stdin is None or sys.stdin.closed:
        raise InputError("<stdin>", "standard input is closed; give a file, or pipe one in")
    try:
        data = sys.stdin.buffer.read(max_bytes + 1)
    except (OSError, ValueError) as error:
        raise InputError("<stdin>", f"cannot be read ({error})") from None
    if len(data) > max_bytes:
        raise InputError("<stdin>", f"is more than the {max_bytes:,} bytes allowed")
    return data


def _unreadable(shown: str, problem: str) -> ParsedFile:
    parsed = ParsedFile(Source(path=shown))
    parsed.diagnostics.append(
        Diagnostic(
            code="E014",
            position=Position(file=shown, line=1, column=1),
            message=f"cannot read the file: {problem}",
            hint="check the path and its permissions",
        )
    )
    return parsed


def _diagnostic(file: str, problem: Problem) -> Diagnostic:
    notes = tuple(
        Note(position=Position(file=file, line=line, column=column), message=message)
        for line, column, message in problem.notes
    )
    return Diagnostic(
        code=CODE_OF_KIND[problem.kind],
        position=Position(file=file, line=problem.line, column=problem.column),
        message=problem.message,
        hint=problem.hint,
        notes=notes,
    )


def parse_text(
    text: str,
    shown_as: str,
    phases: Phases | None = None,
    *,
    outline: bool = False,
    max_words: int = MAX_WORDS,
) -> ParsedFile:
    """Parse the text of one lexicon file; ``outline`` True keeps where its entries are, for
    ``kb.reread.reparse`` to re-read only the entries an edit touches; a section of more than
    ``max_words`` entries stops the reading (E014), a description of more words is refused.

    >>> text = "primitives: {GRASP: grasp, STOP: stop}\\nwords: {KEEP: GRASP and STOP}"
    >>> parsed = parse_text(text, "x.yaml")
    >>> [(w.name, w.kind.value) for w in parsed.words]
    [('GRASP', 'primitive'), ('STOP', 'primitive'), ('KEEP', 'defined')]
    >>> parsed.diagnostics
    []
    """
    walker = Walker(shown_as, max_words)
    parsed = walker.walk(text, phases or Phases(), outline)
    parsed.diagnostics.extend(_hidden_breaks(text, shown_as))
    if walker.sections is not None and "\r" not in text and not has_hidden_breaks(text):
        parsed.outline = Outline(walker.line_count, walker.sections)
    return parsed


HIDDEN_BREAK = re.compile("[\u2028\u2029\x85]")
"""Characters the YAML reader takes for a line break, most editors and tools (grep, diffs) for
a character of the line."""


def has_hidden_breaks(text: str) -> bool:
    """Whether the text holds a character of ``HIDDEN_BREAK``: told at once for ASCII text
    (which Python marks as such), one search of the text otherwise."""
    return not text.isascii() and HIDDEN_BREAK.search(text) is not None


def _hidden_breaks(text: str, shown_as: str) -> Iterator[Diagnostic]:
    """W104 at every character of ``HIDDEN_BREAK`` (none in almost every file)."""
    if not has_hidden_breaks(text):
        return
    line, counted = 1, 0  # the line of offset ``counted``, carried from match to match
    for match in HIDDEN_BREAK.finditer(text):
        line += text.count("\n", counted, match.start())
        counted = match.start()
        line_start = text.rfind("\n", 0, counted) + 1
        yield Diagnostic(
            code="W104",
            position=Position(file=shown_as, line=line, column=counted - line_start + 1),
            message=f"U+{ord(match.group()):04X} here ends the line for YAML, but most editors "
            "and tools show what follows it on this line, and count lines without it",
            hint="replace it by a space, or by a real line break",
        )


class Walker(DescriptionReader):
    """Walks the node tree of one file, collecting words and diagnostics."""

    def __init__(self, shown_as: str, max_words: int = MAX_WORDS) -> None:
        self.file = shown_as
        self.max_words = max_words
        self.too_long = 3 * max_words
        self.parsed = ParsedFile(Source(path=shown_as))
        self.rows: list[dict[str, object]] = []
        """The fields of each word read, validated into ``Word`` models at the end in one call."""
        self.sections: list[Section] | None = None
        """Where the entries of each section are, while an outline is being kept."""
        self.line_count = 0

    # -- positions and diagnostics -------------------------------------------------------------

    def at(self, node: Node) -> Position:
        return Position(file=self.file, line=node.line, column=node.column)

    def report(
        self,
        code: str,
        node: Node | Position,
        message: str,
        hint: str = "",
        notes: tuple[Note, ...] = (),
    ) -> None:
        position = node if isinstance(node, Position) else self.at(node)
        self.parsed.diagnostics.append(
            Diagnostic(code=code, position=position, message=message, hint=hint, notes=notes)
        )

    def problems(self, problems: list[Problem]) -> None:
        for problem in problems:
            if problem.kind is Kind.LIMIT:
                problem = replace(
                    problem,
                    message="cannot read the file: a section or a description of it holds "
                    f"more than the {self.max_words:,} words kb reads in one",
                    hint="split it into files (a directory of them is one lexicon), or raise "
                    "the limit: kb validate --max-words N",
                )
            self.parsed.diagnostics.append(_diagnostic(self.file, problem))

    # -- the file ------------------------------------------------------------------------------

    def walk(self, text: str, phases: Phases, outline: bool = False) -> ParsedFile:
        with phases("parse"):
            parsed = parse_lines(text, max_items=self.max_words)
        self.problems(parsed.problems)
        if outline and not any(problem.kind is Kind.SYNTAX for problem in parsed.problems):
            self.sections, self.line_count = [], text.count("\n") + 1
        for line in parsed.skipped.values():  # a name on a line left out is still declared
            key = line.split(":", 1)[0].strip()
            if NAME_RE.fullmatch(key):
                self.parsed.declared.setdefault(key, WordKind.DEFINED)
        root, parsed.root = parsed.root, None  # so that the walk can let nodes go
        with phases("models"):
            self.file_content(root, bool(parsed.problems))
            self.parsed.words.extend(self.words())
        return self.parsed

    def add(self, row: dict[str, object]) -> None:
        """Keep a word's fields; every ``ROWS_PER_BATCH`` they are validated into models."""
        self.rows.append(row)
        if len(self.rows) >= ROWS_PER_BATCH:
            self.parsed.words.extend(self.words())

    def words(self) -> list[Word]:
        """The rows kept so far as ``Word`` models, validated in one call; a row the model
        refuses is an E002 at its word's line, and the others are kept."""
        rows, self.rows = self.rows, []
        try:
            return WORDS.validate_python(rows)
        except ValidationError as error:
            refused: dict[int, str] = {}
            for problem in error.errors(include_url=False):
                index, *where = problem["loc"]
                assert isinstance(index, int)
                field = ".".join(str(part) for part in where)
                refused.setdefault(index, f"{field}: {problem['msg']}")
            for index, message in sorted(refused.items()):
                row = rows[index]
                position = Position(file=self.file, line=row["line"], column=row["column"])
                self.report("E002", position, f"word {row['name']}: {message}")
            kept = [row for index, row in enumerate(rows) if index not in refused]
            return WORDS.validate_python(kept)

    def file_content(self, root: Node | None, had_problems: bool) -> ParsedFile:
        """Words and diagnostics from the root node of a file."""
        if isinstance(root, Refused):
            return self.parsed
        if root is None or (isinstance(root, Scalar) and root.is_null):
            if not had_problems:
                self.report(
                    "W103",
                    Position(file=self.file, line=1, column=1),
                    "the file is empty",
                    "give it a primitives: or words: section, or delete it",
                )
            return self.parsed
        if not isinstance(root, Mapping):
            self.report(
                "E002",
                root,
                f"the top level is {shape(root)}; it must be a mapping",
                "start the file with 'primitives:' and 'words:' sections",
            )
            return self.parsed
        given, sections = self.top_level(root)
        name = self.optional_text(given.get("name"), "name")
        about = self.optional_text(given.get("description"), "description")
        self.parsed.source = Source(path=self.file, name=name, description=about)
        top_lines = [key.line for key, _ in root.items]
        root.items = []  # the walker owns the tree: each entry is let go once it is read
        for section, node in sorted(sections, key=lambda item: (item[1].line, item[1].column)):
            if self.sections is not None:
                self.outline(section, node, top_lines)
            self.read_section(node, section)
        if not self.parsed.declared and not self.parsed.diagnostics:
            self.report(
                "W103",
                root,
                "the file defines no words",
                "add words under primitives: or words:, or delete the file",
            )
        return self.parsed

    def outline(self, section: str, node: Node, top_lines: list[int]) -> None:
        """Keep where the section's entries are; a section in flow style (``{...}``) keeps none."""
        if not isinstance(node, Mapping):
            return  # no entries: nothing declared
        if node.flow or not node.items:
            self.sections = None
            return
        assert self.sections is not None
        following = bisect_right(top_lines, node.line)
        end = top_lines[following] if following < len(top_lines) else self.line_count + 1
        lines = [key.line for key, _ in node.items]
        self.sections.append(Section(section, node.column, lines, declared_names(node), end))

    def top_level(self, root: Mapping) -> tuple[dict[str, Node], list[tuple[str, Node]]]:
        """The ``name:`` and ``description:`` values, and the sections to read.

        A misspelt section (``primitive:``) is reported once and read as the section it is
        closest to, so its words are still checked and none goes missing from the others.
        """
        given: dict[str, Node] = {}
        sections: list[tuple[str, Node]] = []
        seen: dict[str, Scalar] = {}
        for key_node, value in root.items:
            if not isinstance(key_node, Scalar):
                if not isinstance(key_node, Refused):
                    self.report("E002", key_node, "a key in the top level must be text")
                continue
            key = key_node.value
            if key in seen:
                self.problems([duplicate(key_node, seen[key], "the top level")])
                continue
            seen[key] = key_node
            if key in SECTIONS:
                sections.append((key, value))
            elif key in TOP_KEYS:
                given[key] = value
            else:
                problem = unknown_key(key_node, TOP_KEYS, "the top level")
                guess = closest(key, SECTIONS)
                if guess:
                    sections.append((guess, value))
                elif NAME_RE.fullmatch(key):
                    hint = "words go inside a 'primitives:' or 'words:' section, indented under it"
                    problem = replace(problem, hint=hint)
                self.problems([problem])
        return given, sections

    def optional_text(self, node: Node | None, key: str) -> str | None:
        if node is None or isinstance(node, Refused):
            return None
        if isinstance(node, Scalar):
            return None if node.is_null else node.value
        self.report("E002", node, f"{key!r} must be text, not {shape(node)}")
        return None

    def read_section(self, node: Node, section: str) -> None:
        """Read the entries of a ``primitives:`` or ``words:`` section, in order; the walker
        owns the mapping: its items are taken from it, and each entry let go once read."""
        if isinstance(node, Refused) or (isinstance(node, Scalar) and node.is_null):
            return
        if not isinstance(node, Mapping):
            self.report(
                "E002",
                node,
                f"'{section}:' must be a mapping of words, not {shape(node)}",
                f"write one word a line, indented: {_SHORT_FORMS[section]}",
            )
            return
        read = self.primitive if section == "primitives" else self.defined
        entries, node.items = node.items, []
        entries.reverse()
        while entries:
            key_node, value = entries.pop()
            if not isinstance(key_node, Scalar):
                if not isinstance(key_node, Refused):
                    self.report("E002", key_node, f"a word in '{section}:' must be a plain name")
            elif key_node.value == "<<":
                self.report(
                    "E003",
                    key_node,
                    "YAML merge keys ('<<') are not supported in a lexicon",
                    "write each word out under its section",
                )
            else:
                read(key_node, value)

    def mapping_fields(
        self, node: Mapping, allowed: tuple[str, ...], where: str
    ) -> dict[str, Node]:
        problems: list[Problem] = []
        items = fields(node, allowed, where, problems)
        for problem in problems:
            if problem.kind is Kind.UNKNOWN_KEY and node.flow and _is_fragment(node, problem):
                hint = (
                    "inside {...} a comma ends a value: quote text that holds a comma, "
                    'e.g. gloss: "hand it back, frowning"'
                )
                problem = replace(problem, hint=hint)
            self.problems([problem])
        return {key: value for key, _, value in items}

    # -- the two kinds of entry ----------------------------------------------------------------

    def declare(self, key_node: Scalar, kind: WordKind) -> str | None:
        """Record the name; return it if it is a valid word name."""
        name = key_node.value
        self.parsed.declared.setdefault(name, kind)
        if NAME_RE.fullmatch(name):
            return name
        self.report("E011", key_node, f"{name!r} is not a word name", name_hint(name))
        return None

    def primitive(self, key_node: Scalar, value: Node) -> None:
        name = self.declare(key_node, _PRIMITIVE)
        motor: str | None = None
        gloss: str | None = None
        ok = not isinstance(value, Refused)
        if isinstance(value, Scalar):
            motor = None if value.is_null else value.value
        elif isinstance(value, Mapping):
            given_fields = self.mapping_fields(value, PRIMITIVE_KEYS, f"primitive {key_node.value}")
            gloss = self.optional_text(given_fields.get("gloss"), "gloss")
            given = given_fields.get("motor")
            if given is None or isinstance(given, Scalar):
                motor = None if given is None or given.is_null else given.value
            elif not isinstance(given, Refused):
                self.report(
                    "E002",
                    given,
                    f"the motor program of {key_node.value} must be a name, not {shape(given)}",
                )
                ok = False
        elif ok:
            hint = "a primitive's value is its motor program (e.g. 'grasp') or {motor:, gloss:}"
            if isinstance(value, Seq):
                hint += "; a word made of other words goes under 'words:'"
            self.report(
                "E002",
                value,
                f"primitive {key_node.value} must map to a motor program, not {shape(value)}",
                hint,
            )
            ok = False
        if name and ok:
            self.add(
                {
                    "name": name,
                    "kind": _PRIMITIVE,
                    "motor": motor,
                    "gloss": gloss,
                    "file": self.file,
                    "line": key_node.line,
                    "column": key_node.column,
                }
            )

    def defined(self, key_node: Scalar, value: Node) -> None:
        name = self.declare(key_node, _DEFINED)
        gloss: str | None = None
        described: Node | None = value
        if isinstance(value, Mapping):
            given = self.mapping_fields(value, WORD_KEYS, f"word {key_node.value}")
            gloss = self.optional_text(given.get("gloss"), "gloss")
            described = given.get("is")
            if described is None:
                self.report(
                    "E012",
                    value,
                    f"word {key_node.value} has no 'is:'",
                    "give its description, e.g. {is: GRASP and STOP}",
                )
        if described is None or isinstance(described, Refused):
            return
        description = self.description(key_node, described)
        if name and description is not None:
            words, lines, columns = description
            self.add(
                {
                    "name": name,
                    "kind": _DEFINED,
                    "description": words,
                    "gloss": gloss,
                    "file": self.file,
                    "line": key_node.line,
                    "column": key_node.column,
                    "description_lines": lines,
                    "description_columns": columns,
                }
            )


def declared_names(section: Mapping) -> list[str | None]:
    """The name each entry of a section declares (None for a key that declares none)."""
    return [
        key.value if isinstance(key, Scalar) and key.value != "<<" else None
        for key, _ in section.items
    ]


def _is_fragment(node: Mapping, problem: Problem) -> bool:
    """Whether the unknown key is a bare fragment of text after a comma inside ``{...}``."""
    for key_node, value in node.items:
        if key_node.line == problem.line and key_node.column == problem.column:
            return isinstance(value, Scalar) and value.is_null and not value.value
    return False
