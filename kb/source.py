"""Reading one lexicon file: YAML nodes to ``Word`` models, with a diagnostic for every slip.

PyYAML's libyaml composer (``yaml.compose`` with ``CSafeLoader``) gives the node tree with the
line and column of every key and value, about fifteen times faster than ruamel.yaml on a
100,000-word lexicon. Nothing is constructed from the nodes by YAML's own rules: every scalar
is read as the text it is, so a word named ``NO`` or ``ON`` stays a word, never a boolean, and
a key given twice is caught here instead of being overwritten.
"""

from __future__ import annotations

import re
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from groundwork.suggest import closest
from kb.diagnostics import Diagnostic, Note
from kb.model import NAME_RE, Position, Source, Word, WordKind
from kb.performance import Phases

TOP_KEYS = ("name", "description", "primitives", "words")
PRIMITIVE_KEYS = ("motor", "gloss")
WORD_KEYS = ("is", "gloss")
CONNECTIVE = "and"

_NULL = "tag:yaml.org,2002:null"
_TOKEN = re.compile(r"\S+")
_PLAIN_DESCRIPTION = re.compile(r"[A-Z][A-Z0-9_]*(?: and [A-Z][A-Z0-9_]*)*")
_SHORT_FORMS = {
    "primitives": "PUSH: push   (or PUSH: {motor: push, gloss: ...})",
    "words": "KEEP: GRASP and STOP   (or KEEP: {is: [GRASP, STOP], gloss: ...})",
}


@dataclass
class ParsedFile:
    """What one file gave: its words in order, the names it tried to declare, and its problems."""

    source: Source
    words: list[Word] = field(default_factory=list)
    declared: dict[str, WordKind] = field(default_factory=dict)
    """Every name the file declares, including those whose entry had an error."""
    diagnostics: list[Diagnostic] = field(default_factory=list)


def parse_file(path: Path, shown_as: str | None = None, phases: Phases | None = None) -> ParsedFile:
    """Parse one lexicon file; ``shown_as`` is the path printed in diagnostics."""
    shown = shown_as or str(path)
    try:
        with phases("read") if phases else nullcontext():
            data = path.read_bytes()
    except OSError as error:
        parsed = ParsedFile(Source(path=shown))
        reason = error.strerror or str(error)
        parsed.diagnostics.append(
            Diagnostic(
                code="E014",
                position=Position(file=shown, line=1, column=1),
                message=f"cannot read the file: {reason}",
                hint="check the path and its permissions",
            )
        )
        return parsed
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        parsed = ParsedFile(Source(path=shown))
        line = data.count(b"\n", 0, error.start) + 1
        column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
        parsed.diagnostics.append(
            Diagnostic(
                code="E014",
                position=Position(file=shown, line=line, column=column),
                message=f"the file is not UTF-8 text (byte 0x{data[error.start]:02x})",
                hint="save the file as UTF-8",
            )
        )
        return parsed
    return parse_text(text, shown, phases)


def parse_text(text: str, shown_as: str, phases: Phases | None = None) -> ParsedFile:
    """Parse the text of one lexicon file.

    >>> text = "primitives: {GRASP: grasp, STOP: stop}\\nwords: {KEEP: GRASP and STOP}"
    >>> parsed = parse_text(text, "x.yaml")
    >>> [(w.name, w.kind.value) for w in parsed.words]
    [('GRASP', 'primitive'), ('STOP', 'primitive'), ('KEEP', 'defined')]
    >>> parsed.diagnostics
    []
    """
    return _Walker(shown_as).walk(text, phases or Phases())


class _Walker:
    """Walks the node tree of one file, collecting words and diagnostics."""

    def __init__(self, shown_as: str) -> None:
        self.file = shown_as
        self.parsed = ParsedFile(Source(path=shown_as))

    # -- positions and diagnostics -------------------------------------------------------------

    def where(self, node: yaml.Node) -> dict[str, str | int]:
        """The ``file``, ``line`` and ``column`` fields of a word written at ``node``."""
        mark = node.start_mark
        return {"file": self.file, "line": mark.line + 1, "column": mark.column + 1}

    def at(self, node: yaml.Node) -> Position:
        mark = node.start_mark
        return Position(file=self.file, line=mark.line + 1, column=mark.column + 1)

    def report(
        self,
        code: str,
        node: yaml.Node | Position,
        message: str,
        hint: str = "",
        notes: tuple[Note, ...] = (),
    ) -> None:
        position = node if isinstance(node, Position) else self.at(node)
        self.parsed.diagnostics.append(
            Diagnostic(code=code, position=position, message=message, hint=hint, notes=notes)
        )

    # -- the file ------------------------------------------------------------------------------

    def walk(self, text: str, phases: Phases) -> ParsedFile:
        try:
            with phases("parse"):
                root = yaml.compose(text, Loader=yaml.CSafeLoader)
        except yaml.MarkedYAMLError as error:
            self._syntax_error(error, text)
            return self.parsed
        except yaml.YAMLError as error:  # a reader error: a character YAML does not allow
            position = getattr(error, "position", 0)
            line = text.count("\n", 0, position) + 1
            column = position - (text.rfind("\n", 0, position) + 1) + 1
            self.report(
                "E001",
                Position(file=self.file, line=line, column=column),
                f"not valid YAML: {error}",
                "remove the control character",
            )
            return self.parsed
        with phases("models"):
            return self.file_content(root)

    def file_content(self, root: yaml.Node | None) -> ParsedFile:
        """Words and diagnostics from the root node of a file."""
        if root is None or _is_null(root):
            self.report(
                "W103",
                Position(file=self.file, line=1, column=1),
                "the file is empty",
                "give it a primitives: or words: section, or delete it",
            )
            return self.parsed
        if not isinstance(root, yaml.MappingNode):
            self.report(
                "E002",
                root,
                f"the top level is {_shape(root)}; it must be a mapping",
                "start the file with 'primitives:' and 'words:' sections",
            )
            return self.parsed
        sections: dict[str, yaml.Node] = {}
        for key, value in self.mapping_items(root, TOP_KEYS, "the top level", is_section=True):
            sections[key] = value
        name = self.optional_text(sections.get("name"), "name")
        about = self.optional_text(sections.get("description"), "description")
        self.parsed.source = Source(path=self.file, name=name, description=about)
        entries = [
            (section, key_node, value)
            for section in ("primitives", "words")
            if section in sections
            for key_node, value in self.section_entries(sections[section], section)
        ]
        entries.sort(key=lambda entry: (entry[1].start_mark.line, entry[1].start_mark.column))
        for section, key_node, value in entries:
            if section == "primitives":
                self.primitive(key_node, value)
            else:
                self.defined(key_node, value)
        if not self.parsed.declared and not self.parsed.diagnostics:
            self.report(
                "W103",
                root,
                "the file defines no words",
                "add words under primitives: or words:, or delete the file",
            )
        return self.parsed

    def _syntax_error(self, error: yaml.MarkedYAMLError, text: str) -> None:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        what = " ".join(part for part in (error.context, error.problem) if part)
        hint = "check the indentation and the quoting around this position"
        lines = text.splitlines()
        found = lines[line - 1][column - 1 : column] if line <= len(lines) else ""
        if found == "\t":
            hint = "YAML does not allow tabs for indentation: indent with spaces"
        elif "expected a single document" in what:
            hint = "a lexicon file holds one YAML document: remove the second '---'"
        self.report(
            "E001",
            Position(file=self.file, line=line, column=column),
            f"not valid YAML: {what}",
            hint,
        )

    # -- mappings ------------------------------------------------------------------------------

    def mapping_items(
        self, node: yaml.MappingNode, allowed: tuple[str, ...], where: str, is_section: bool = False
    ) -> list[tuple[str, yaml.Node]]:
        """The items of a fixed-key mapping, reporting unknown, repeated and non-text keys."""
        seen: dict[str, yaml.Node] = {}
        items = []
        for key_node, value in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                self.report("E002", key_node, f"a key in {where} must be plain text")
                continue
            key = key_node.value
            if key in seen:
                first = self.at(seen[key])
                self.report(
                    "E007",
                    key_node,
                    f"{key!r} is given twice in {where}",
                    "merge the two into one",
                    (Note(position=first, message=f"{key!r} first given here"),),
                )
                continue
            seen[key] = key_node
            if key not in allowed:
                fragment = node.flow_style and _is_null(value) and not value.value
                self.unknown_key(key_node, key, allowed, where, is_section, fragment)
                continue
            items.append((key, value))
        return items

    def unknown_key(
        self,
        node: yaml.Node,
        key: str,
        allowed: tuple[str, ...],
        where: str,
        is_section: bool,
        fragment: bool,
    ) -> None:
        guess = closest(key, allowed)
        known = ", ".join(allowed)
        if fragment:
            hint = (
                "inside {...} a comma ends a value: quote text that holds a comma, "
                'e.g. gloss: "hand it back, frowning"'
            )
        elif guess:
            hint = f"did you mean {guess!r}? ({where} takes {known})"
        elif is_section and NAME_RE.match(key):
            hint = "words go inside a 'primitives:' or 'words:' section, indented under it"
        else:
            hint = f"{where} takes {known}"
        self.report("E003", node, f"unknown key {key!r} in {where}", hint)

    def optional_text(self, node: yaml.Node | None, key: str) -> str | None:
        if node is None:
            return None
        if isinstance(node, yaml.ScalarNode):
            return None if _is_null(node) else node.value
        self.report("E002", node, f"{key!r} must be text, not {_shape(node)}")
        return None

    def section_entries(
        self, node: yaml.Node, section: str
    ) -> list[tuple[yaml.ScalarNode, yaml.Node]]:
        """The (name, value) pairs of a ``primitives:`` or ``words:`` section."""
        if _is_null(node):
            return []
        if not isinstance(node, yaml.MappingNode):
            self.report(
                "E002",
                node,
                f"'{section}:' must be a mapping of words, not {_shape(node)}",
                f"write one word a line, indented: {_SHORT_FORMS[section]}",
            )
            return []
        entries = []
        for key_node, value in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                self.report("E002", key_node, f"a word in '{section}:' must be a plain name")
                continue
            if key_node.value == "<<":
                self.report(
                    "E003",
                    key_node,
                    "YAML merge keys ('<<') are not supported in a lexicon",
                    "write each word out under its section",
                )
                continue
            entries.append((key_node, value))
        return entries

    # -- the two kinds of entry ----------------------------------------------------------------

    def declare(self, key_node: yaml.ScalarNode, kind: WordKind) -> str | None:
        """Record the name; return it if it is a valid word name."""
        name = key_node.value
        self.parsed.declared.setdefault(name, kind)
        if NAME_RE.match(name):
            return name
        self.report("E011", key_node, f"{name!r} is not a word name", _name_hint(name))
        return None

    def primitive(self, key_node: yaml.ScalarNode, value: yaml.Node) -> None:
        name = self.declare(key_node, WordKind.PRIMITIVE)
        motor: str | None = None
        gloss: str | None = None
        ok = True
        if isinstance(value, yaml.ScalarNode):
            motor = None if _is_null(value) else value.value
        elif isinstance(value, yaml.MappingNode):
            fields = dict(self.mapping_items(value, PRIMITIVE_KEYS, f"primitive {key_node.value}"))
            gloss = self.optional_text(fields.get("gloss"), "gloss")
            given = fields.get("motor")
            if given is None or isinstance(given, yaml.ScalarNode):
                motor = None if given is None or _is_null(given) else given.value
            else:
                self.report(
                    "E002",
                    given,
                    f"the motor program of {key_node.value} must be a name, not {_shape(given)}",
                )
                ok = False
        else:
            hint = "a primitive's value is its motor program (e.g. 'grasp') or {motor:, gloss:}"
            if isinstance(value, yaml.SequenceNode):
                hint += "; a word made of other words goes under 'words:'"
            self.report(
                "E002",
                value,
                f"primitive {key_node.value} must map to a motor program, not {_shape(value)}",
                hint,
            )
            ok = False
        if name and ok:
            self.parsed.words.append(
                Word(
                    name=name,
                    kind=WordKind.PRIMITIVE,
                    motor=motor,
                    gloss=gloss,
                    **self.where(key_node),
                )
            )

    def defined(self, key_node: yaml.ScalarNode, value: yaml.Node) -> None:
        name = self.declare(key_node, WordKind.DEFINED)
        gloss: str | None = None
        described: yaml.Node | None = value
        if isinstance(value, yaml.MappingNode):
            fields = dict(self.mapping_items(value, WORD_KEYS, f"word {key_node.value}"))
            gloss = self.optional_text(fields.get("gloss"), "gloss")
            described = fields.get("is")
            if described is None:
                self.report(
                    "E012",
                    value,
                    f"word {key_node.value} has no 'is:'",
                    "give its description, e.g. {is: GRASP and STOP}",
                )
        description = self.description(key_node, described) if described is not None else None
        if name and description is not None:
            words, lines, columns = description
            self.parsed.words.append(
                Word(
                    name=name,
                    kind=WordKind.DEFINED,
                    description=words,
                    gloss=gloss,
                    **self.where(key_node),
                    description_lines=lines,
                    description_columns=columns,
                )
            )

    # -- descriptions --------------------------------------------------------------------------

    def description(
        self, key_node: yaml.ScalarNode, node: yaml.Node
    ) -> tuple[tuple[str, ...], tuple[int, ...], tuple[int, ...]] | None:
        """The words of a description, their lines and their columns; None after saying why not."""
        owner = key_node.value
        if isinstance(node, yaml.ScalarNode):
            if _is_null(node) or not node.value.strip():
                return self.empty_description(owner, key_node if _is_null(node) else node)
            tokens = self.split_description(owner, node)
        elif isinstance(node, yaml.SequenceNode):
            if not node.value:
                return self.empty_description(owner, node)
            tokens = []
            for item in node.value:
                if not isinstance(item, yaml.ScalarNode):
                    self.report(
                        "E002",
                        item,
                        f"an item of {owner}'s description must be a word, not {_shape(item)}",
                    )
                    return None
                mark = item.start_mark
                tokens.append((item.value, (mark.line + 1, mark.column + 1)))
        else:
            self.report(
                "E002",
                node,
                f"the description of {owner} must be 'A and B' or a list, not {_shape(node)}",
                "write KEEP: GRASP and STOP, or KEEP: [GRASP, STOP]",
            )
            return None
        if tokens is None:
            return None
        ok = True
        for token, (line, column) in tokens:
            if NAME_RE.match(token):
                continue
            ok = False
            hint = "give one word per list item" if " " in token.strip() else _name_hint(token)
            self.report(
                "E011",
                Position(file=self.file, line=line, column=column),
                f"{token!r} in the description of {owner} is not a word name",
                hint,
            )
        if not ok:
            return None
        words = tuple(token for token, _ in tokens)
        return words, tuple(at[0] for _, at in tokens), tuple(at[1] for _, at in tokens)

    def empty_description(self, owner: str, node: yaml.Node) -> None:
        self.report(
            "E010",
            node,
            f"the description of {owner} is empty",
            "say what it is made of, e.g. GRASP and STOP, or move it to primitives:",
        )

    def split_description(
        self, owner: str, node: yaml.ScalarNode
    ) -> list[tuple[str, tuple[int, int]]] | None:
        """Split ``A and B and C`` into words with their positions.

        Positions are exact for a one-line plain or quoted scalar; for a scalar spread over
        several lines every word gets the scalar's own position.
        """
        start = node.start_mark
        single_line = start.line == node.end_mark.line
        offset = 1 if node.style in ('"', "'") else 0  # libyaml gives plain scalars style ""
        line, column = start.line + 1, start.column + 1 + offset
        if single_line and _PLAIN_DESCRIPTION.fullmatch(node.value):  # the common case, fast
            tokens = []
            for word in node.value.split(" and "):
                tokens.append((word, (line, column)))
                column += len(word) + 5
            return tokens
        tokens = []
        for index, match in enumerate(_TOKEN.finditer(node.value)):
            token = match.group()
            column = start.column + 1 + (offset + match.start() if single_line else 0)
            where = (start.line + 1, column)
            expect_word = index % 2 == 0
            if expect_word and token == CONNECTIVE:
                return self.bad_description(owner, where, "expected a word, found 'and'")
            if not expect_word and token != CONNECTIVE:
                previous = tokens[-1][0]
                return self.bad_description(
                    owner, where, f"expected 'and' between {previous!r} and {token!r}"
                )
            if expect_word:
                if index == 0 and token.lower() == "is":
                    return self.bad_description(
                        owner,
                        where,
                        "a description does not start with 'is'",
                        "leave out 'is': write KEEP: GRASP and STOP",
                    )
                if token.endswith(","):
                    return self.bad_description(owner, where, f"{token!r} ends in a comma")
                tokens.append((token, where))
        if node.value.split()[-1] == CONNECTIVE:
            end = node.end_mark
            return self.bad_description(
                owner, (end.line + 1, end.column + 1), "the description ends in 'and'"
            )
        return tokens

    def bad_description(
        self,
        owner: str,
        where: tuple[int, int],
        problem: str,
        hint: str = "write the words separated by ' and ' (GRASP and STOP), or as a list",
    ) -> None:
        position = Position(file=self.file, line=where[0], column=where[1])
        self.report("E013", position, f"in the description of {owner}: {problem}", hint)


def _name_hint(text: str) -> str:
    """What a word name looks like, and the name ``text`` was probably meant to be.

    >>> _name_hint("move-arm").split(": ")[-1]
    "did you mean 'MOVE_ARM'?"
    """
    hint = "word names are upper-case letters, digits and '_', starting with a letter"
    upper = re.sub(r"[^A-Z0-9_]", "_", text.upper())
    return f"{hint}: did you mean {upper!r}?" if NAME_RE.match(upper) else hint


def _is_null(node: yaml.Node) -> bool:
    return isinstance(node, yaml.ScalarNode) and node.tag == _NULL


def _shape(node: yaml.Node) -> str:
    if isinstance(node, yaml.MappingNode):
        return "a mapping"
    if isinstance(node, yaml.SequenceNode):
        return "a list"
    return f"the text {node.value!r}"
