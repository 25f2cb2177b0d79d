"""The strict YAML reader every user-written file goes through (lexicons, scenes, configs).

libyaml's event stream is composed into small nodes that know their 1-based line and column.
Nothing is constructed by YAML's own rules unless asked (``to_python``), so ``NO`` stays text;
tags, anchors and aliases are refused (``!!null pull`` cannot silently mean "no value", an
alias cannot multiply a small file into a huge one), nesting is bounded, and every problem is
collected as a ``Problem`` instead of stopping at the first. A syntax error is placed on the
line where the mistake is (a key without its ``:`` is reported on its own line, not on the
next), and the rest of the file is still read where a repair of that line lets the parser go on.

The API, smallest first::

    root, problems = parse(text)              # Node | None, list[Problem]
    items = fields(root, ("a", "b"), "the top level", problems)   # fixed keys: unknown
                                              # (did-you-mean), repeated and non-text keys
    root, problems = read(path)               # the same for a file, read safely

``groundwork.yamlmodel`` turns the nodes into plain data and pydantic models
(``load_model(path, Model)``: the file as a model, or a ``YamlError`` listing every problem).

>>> root, problems = parse("size: [1, 2]\\nname: table\\n")
>>> [key.value for key, _ in root.items], problems
(['size', 'name'], [])
>>> _, problems = parse("a: 1\\nb: !!str 2\\n")
>>> print(problems[0])
2:4: the tag '!!str' is not allowed here
"""

from __future__ import annotations

import re
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path

import yaml

from groundwork.errors import InputError
from groundwork.files import read_bytes
from groundwork.suggest import closest
from groundwork.yamlsyntax import diagnose

MAX_DEPTH = 64
"""Nesting deeper than this is refused: no file we read needs a tenth of it."""

MAX_REPAIRS = 10
"""Syntax errors repaired (and the file read again) before the reader gives up on the rest."""

LINE_BREAK = re.compile("\r\n|[\r\n\x85\u2028\u2029]")
"""The line breaks libyaml counts lines by (YAML 1.1's), so a mark's line is an index here."""


class Kind(StrEnum):
    """What kind of problem: a reader maps these to its own codes."""

    SYNTAX = "syntax"
    ENCODING = "encoding"
    FEATURE = "feature"
    """A tag, an anchor, an alias or too deep a nesting."""
    LIMIT = "limit"
    """A mapping or list of more items than the reader was told to take."""
    DUPLICATE = "duplicate"
    UNKNOWN_KEY = "unknown-key"
    TYPE = "type"
    VALUE = "value"
    MISSING = "missing"


@dataclass(frozen=True, slots=True)
class Problem:
    """One problem at a 1-based line and column, with what to do and related places."""

    kind: Kind
    line: int
    column: int
    message: str
    hint: str = ""
    notes: tuple[tuple[int, int, str], ...] = ()
    """(line, column, message) of related places: the first of two repeated keys."""

    def __str__(self) -> str:
        return f"{self.line}:{self.column}: {self.message}"


def _at(kind: Kind, mark: yaml.Mark, message: str, hint: str = "") -> Problem:
    """A problem at one of libyaml's (0-based) marks."""
    return Problem(kind, mark.line + 1, mark.column + 1, message, hint)


@dataclass(slots=True, eq=False)
class Node:
    """A YAML node and where it starts."""

    line: int
    column: int


@dataclass(slots=True, eq=False)
class Scalar(Node):
    """Text as written; ``style`` is '' for plain, "'" or '"' for quoted, '|' or '>' for block."""

    value: str
    style: str
    end_line: int
    end_column: int

    @property
    def is_null(self) -> bool:
        """An empty or ``~``/``null`` plain scalar: YAML's "no value"."""
        return not self.style and self.value in _NULLS


@dataclass(slots=True, eq=False)
class Mapping(Node):
    """Key-value pairs in the order written (repeats kept: ``fields`` and ``to_python`` say)."""

    items: list[tuple[Node, Node]] = field(default_factory=list)
    flow: bool = False


@dataclass(slots=True, eq=False)
class Seq(Node):
    """A list."""

    items: list[Node] = field(default_factory=list)
    flow: bool = False


@dataclass(slots=True, eq=False)
class Refused(Node):
    """A node already reported (an alias): readers skip it without a knock-on problem."""


_NULLS = frozenset(("", "~", "null", "Null", "NULL"))
_TAG_SHORT = "tag:yaml.org,2002:"


def shape(node: Node) -> str:
    """What a node is, for messages: 'a mapping', 'a list' or "the text 'x'"."""
    if isinstance(node, Mapping):
        return "a mapping"
    if isinstance(node, Seq):
        return "a list"
    if isinstance(node, Scalar):
        return f"the text {node.value!r}"
    return "an alias"


# -- parsing -------------------------------------------------------------------------------------


def decode(data: bytes) -> tuple[str | None, list[Problem]]:
    """UTF-8 text, or None and the problem naming the line and column of the first bad byte."""
    try:
        return data.decode("utf-8"), []
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
        problem = Problem(
            Kind.ENCODING,
            line,
            column,
            f"the file is not UTF-8 text (byte 0x{data[error.start]:02x})",
            "save the file as UTF-8",
        )
        return None, [problem]


@dataclass
class Parsed:
    """What ``parse_lines`` gives: the root, the problems, and the lines it had to leave out."""

    root: Node | None
    problems: list[Problem]
    skipped: dict[int, str] = field(default_factory=dict)
    """Line number -> the text of a line a syntax error made the reader leave out."""


def parse(
    text: str, *, max_depth: int = MAX_DEPTH, max_items: int = sys.maxsize
) -> tuple[Node | None, list[Problem]]:
    """The root node of one YAML document (None if empty or unreadable) and every problem.

    A mapping or list of more than ``max_items`` items stops the reading (a LIMIT problem,
    no root): what a huge file would build is never built.
    """
    parsed = parse_lines(text, max_depth=max_depth, max_items=max_items)
    return parsed.root, parsed.problems


def parse_lines(text: str, *, max_depth: int = MAX_DEPTH, max_items: int = sys.maxsize) -> Parsed:
    """``parse``, also saying which lines a syntax error made it repair or leave out.

    After a syntax error the mistaken line is repaired (a ``:`` added after a key that lacks
    it) or blanked, and the text read again, up to ``MAX_REPAIRS`` times; the other problems
    are those of the last reading.

    >>> parsed = parse_lines("words:\\n  KEEP GRASP\\n  HOLD: GRASP\\n")
    >>> print(parsed.problems[0])
    2:3: not valid YAML: this line has no ':' after its key
    >>> [key.value for key, _ in parsed.root.items[0][1].items]
    ['KEEP', 'HOLD']
    """
    syntax: list[Problem] = []
    skipped: dict[int, str] = {}
    lines: list[str] | None = None
    while True:
        problems: list[Problem] = []
        try:
            root = _compose(yaml.CSafeLoader(text), problems, max_depth, max_items)
            return Parsed(root, syntax + problems, skipped)
        except yaml.MarkedYAMLError as error:
            if lines is None:
                lines = LINE_BREAK.split(text)
            found = diagnose(error, lines)
            problem = Problem(Kind.SYNTAX, found.line, found.column, found.message, found.hint)
            repaired = found.repaired
        except yaml.YAMLError as error:  # a reader error: a character YAML does not allow
            position = getattr(error, "position", 0)
            breaks = [match.end() for match in LINE_BREAK.finditer(text, 0, position)]
            line, start = len(breaks) + 1, breaks[-1] if breaks else 0
            character = getattr(error, "character", 0)
            code = f"#x{ord(character) if isinstance(character, str) else character:04x}"
            problem = Problem(
                Kind.SYNTAX,
                line,
                position - start + 1,
                f"not valid YAML: the control character {code} is not allowed",
                'remove it (write it escaped inside double quotes if it is meant: "\\x07")',
            )
            lines = LINE_BREAK.split(text)
            row = lines[line - 1]
            repaired = row[: position - start] + " " + row[position - start + 1 :]
        syntax.append(problem)
        index = problem.line - 1
        if len(syntax) > MAX_REPAIRS or index >= len(lines) or lines[index] == repaired:
            return Parsed(None, syntax, skipped)
        skipped.setdefault(problem.line, lines[index])
        lines[index] = repaired if repaired is not None else ""
        text = "\n".join(lines)


def _compose(
    loader: yaml.CSafeLoader, problems: list[Problem], max_depth: int, max_items: int
) -> Node | None:
    """Nodes from libyaml's events, iteratively; tags, anchors, aliases and depth checked.

    The hot loop of every big lexicon: the open collection's item list, whether it is a list
    and the key waiting for its value are kept in locals, the parents' on a stack.
    """
    get = loader.get_event
    scalar_event, alias_event = yaml.ScalarEvent, yaml.AliasEvent
    mapping_start, sequence_start = yaml.MappingStartEvent, yaml.SequenceStartEvent
    ends = (yaml.MappingEndEvent, yaml.SequenceEndEvent)
    parents: list[tuple[Node, list, bool, Node | None]] = []
    current: Node | None = None  # the open collection
    items: list = []
    in_list = False
    key: Node | None = None
    root: Node | None = None
    documents = 0
    last, line = -1, 0  # the last scalar's line, 0-based and 1-based
    while True:
        event = get()
        kind = type(event)
        if kind is scalar_event:
            mark, end = event.start_mark, event.end_mark
            if mark.line != last:  # a key and its value share one int for their line
                last, line = mark.line, mark.line + 1
            node: Node = Scalar(
                line, mark.column + 1, event.value, event.style or "",
                line if end.line == mark.line else end.line + 1, end.column + 1,
            )  # fmt: skip
            if event.tag is not None or event.anchor is not None:
                _feature(event, problems)
        elif kind is mapping_start or kind is sequence_start:
            mark = event.start_mark
            collection = (Mapping if kind is mapping_start else Seq)(
                mark.line + 1, mark.column + 1, flow=bool(event.flow_style)
            )
            if event.tag is not None or event.anchor is not None:
                _feature(event, problems)
            if len(parents) + (current is not None) >= max_depth:
                message = f"nesting deeper than {max_depth} levels"
                hint = "no file of this kind needs it: flatten the structure"
                problems.append(_at(Kind.FEATURE, mark, message, hint))
                return None
            if current is not None:
                parents.append((current, items, in_list, key))
            current, items, in_list, key = (
                collection,
                collection.items,
                kind is sequence_start,
                None,
            )
            continue
        elif kind in ends:
            node = current  # type: ignore[assignment]
            if not parents:
                root, current = node, None
                continue
            current, items, in_list, key = parents.pop()
        elif kind is alias_event:
            mark = event.start_mark
            node = Refused(mark.line + 1, mark.column + 1)
            message = f"aliases ('*{event.anchor}') are not allowed"
            problems.append(
                _at(Kind.FEATURE, mark, message, "write the value out where it is needed")
            )
        elif kind is yaml.DocumentStartEvent:
            documents += 1
            if documents > 1:
                message = "not valid YAML: expected a single document in the stream"
                hint = "the file holds one YAML document: remove the second '---'"
                problems.append(_at(Kind.SYNTAX, event.start_mark, message, hint))
                return root
            continue
        elif kind is yaml.StreamEndEvent:
            return root
        else:  # stream start, document end
            continue
        if current is None:
            root = node
            continue
        if in_list:
            items.append(node)
        elif key is None:
            key = node
            continue
        else:
            items.append((key, node))
            key = None
        if len(items) > max_items:
            message = f"more than {max_items:,} items in one {shape(current)[2:]}"
            problems.append(Problem(Kind.LIMIT, current.line, current.column, message))
            return None


def _feature(event: yaml.NodeEvent, problems: list[Problem]) -> None:
    mark = event.start_mark
    if event.anchor is not None:
        problems.append(
            _at(
                Kind.FEATURE,
                mark,
                f"anchors ('&{event.anchor}') are not allowed",
                "write the value out where it is needed",
            )
        )
    tag = getattr(event, "tag", None)
    if tag is not None:
        shown = "!!" + tag[len(_TAG_SHORT) :] if tag.startswith(_TAG_SHORT) else tag
        problems.append(
            _at(
                Kind.FEATURE,
                mark,
                f"the tag {shown!r} is not allowed here",
                "leave the tag out (quote the value if it must stay text)",
            )
        )


# -- reading nodes -------------------------------------------------------------------------------


def fields(
    node: Mapping, allowed: Sequence[str], where: str, problems: list[Problem]
) -> list[tuple[str, Scalar, Node]]:
    """The (key, key node, value) items of a mapping with fixed keys, in order.

    Unknown keys (with a did-you-mean), keys given twice and keys that are not text are
    reported and left out.
    """
    seen: dict[str, Scalar] = {}
    items = []
    for key_node, value in node.items:
        if not isinstance(key_node, Scalar):
            if not isinstance(key_node, Refused):
                problems.append(
                    Problem(
                        Kind.TYPE, key_node.line, key_node.column, f"a key in {where} must be text"
                    )
                )
            continue
        key = key_node.value
        if key in seen:
            problems.append(duplicate(key_node, seen[key], where))
            continue
        seen[key] = key_node
        if key not in allowed:
            problems.append(unknown_key(key_node, allowed, where))
            continue
        items.append((key, key_node, value))
    return items


def duplicate(key_node: Scalar, first: Scalar, where: str) -> Problem:
    """The problem of a key given a second time."""
    key = key_node.value
    return Problem(
        Kind.DUPLICATE,
        key_node.line,
        key_node.column,
        f"{key!r} is given twice in {where}",
        "merge the two into one",
        ((first.line, first.column, f"{key!r} first given here"),),
    )


def unknown_key(key_node: Scalar, allowed: Sequence[str], where: str) -> Problem:
    """The problem of a key that is not one of ``allowed``, with the closest that is."""
    guess = closest(key_node.value, list(allowed))
    known = ", ".join(allowed)
    hint = f"did you mean {guess!r}? ({where} takes {known})" if guess else f"{where} takes {known}"
    return Problem(
        Kind.UNKNOWN_KEY,
        key_node.line,
        key_node.column,
        f"unknown key {key_node.value!r} in {where}",
        hint,
    )


# -- whole files -------------------------------------------------------------------------------


class YamlError(InputError):
    """A file with problems; ``problems`` holds every one, the message lists them all."""

    def __init__(self, path: Path | str, problems: Sequence[Problem]) -> None:
        first = problems[0]
        super().__init__(path, first.message, first.line, first.column)
        self.problems = tuple(problems)
        self.args = ("\n".join(self.lines()),)

    def lines(self) -> Iterator[str]:
        """``path:line:col: message`` for each problem, then its hint."""
        for problem in self.problems:
            yield f"{self.path}:{problem}"
            if problem.hint:
                yield f"    hint: {problem.hint}"

    def __str__(self) -> str:
        return str(self.args[0])


def read(path: Path | str, *, max_depth: int = MAX_DEPTH) -> tuple[Node | None, list[Problem]]:
    """``parse`` of a file read safely (never blocking on a FIFO or device).

    Raises ``InputError`` when the file cannot be read.
    """
    data = read_bytes(Path(path))
    text, problems = decode(data)
    if text is None:
        return None, problems
    return parse(text, max_depth=max_depth)
