"""From paths to a checked lexicon: ``validate`` reports, ``load`` returns a knowledge base."""

from __future__ import annotations

import os
from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from groundwork import DISTRIBUTION
from kb.checks import Draft, generations, run_checks
from kb.diagnostics import Report, Severity
from kb.errors import LexiconError, UsageError
from kb.expansion import MAX_EXPANSION
from kb.model import Lexicon, Position, WordKind
from kb.performance import Phases, paused_gc
from kb.source import MAX_FILE_BYTES, MAX_WORDS, ParsedFile, parse_file, parse_text

if TYPE_CHECKING:
    import networkx as nx

    from kb.knowledge import KnowledgeBase

LEXICON_SUFFIXES = (".yaml", ".yml")
SHIPPED_LEXICON_NAME = "stramandinoli2011.yaml"
STDIN = "-"
"""The path that means standard input (shown as ``<stdin>`` in diagnostics)."""

PathLike = str | Path


def shipped_lexicon_dir() -> Path:
    """The ``lexicon/`` directory: inside the installed package, or beside it in a checkout."""
    installed = Path(__file__).with_name("lexicon")
    return installed if installed.is_dir() else Path(__file__).parents[1] / "lexicon"


def shipped_schema(kind: str) -> Path:
    """The JSON Schema of a ``kind`` of file (lexicon, scene, config, objects) as installed:
    ``schemas/`` beside the shipped lexicons' directory, in the wheel as in a checkout, so the
    shipped lexicons' modeline (``$schema=../schemas/lexicon.schema.json``) resolves in both.

    >>> shipped_schema("lexicon").name
    'lexicon.schema.json'
    """
    return shipped_lexicon_dir().parent / "schemas" / f"{kind}.schema.json"


def schema_id(kind: str) -> str:
    """The stable ``$id`` of a kind's schema (an identifier, not a place to fetch it from).

    >>> schema_id("lexicon")
    'urn:groundwork-transfer:schema:lexicon'
    """
    return f"urn:{DISTRIBUTION}:schema:{kind}"


def default_lexicon() -> Path:
    """The paper's lexicon, used whenever no path is given."""
    return shipped_lexicon_dir() / SHIPPED_LEXICON_NAME


def lexicon_files(paths: Iterable[PathLike] | None = None) -> list[tuple[Path | None, str]]:
    """Each lexicon file with the path diagnostics show for it (``None`` for standard input,
    given as ``-``).

    A directory contributes its ``*.yaml`` and ``*.yml`` files at any depth, in sorted order;
    a file reached twice (``kb validate dir/ dir/a.yaml``) is read once, where first given.
    Raises ``UsageError`` for a path that does not exist or a directory with no lexicon files.
    """
    given = [Path(p) if str(p) != STDIN else None for p in paths] if paths else [default_lexicon()]
    files: list[tuple[Path | None, str]] = []
    seen: set[Path | None] = set()

    def add(path: Path | None, shown: str) -> None:
        key = Path(os.path.realpath(path)) if path is not None else None  # a loop: as is
        if key not in seen:
            seen.add(key)
            files.append((path, shown))

    for path in given:
        try:
            is_dir = path is not None and path.is_dir()
        except OSError as error:  # a name longer than the file system allows, say
            raise UsageError(f"{path}: {(error.strerror or str(error)).lower()}") from None
        if path is None:
            add(None, "<stdin>")
        elif is_dir:
            found = sorted(
                p for p in path.rglob("*") if p.suffix in LEXICON_SUFFIXES and p.is_file()
            )
            if not found:
                raise UsageError(f"{path}: no lexicon files (*.yaml, *.yml) in this directory")
            for p in found:
                add(p, str(p))
        elif path.exists() or path.is_symlink():
            add(path, str(path))
        else:
            raise UsageError(f"{path}: no such file or directory")
    return files


@dataclass(frozen=True)
class Reading:
    """A validation run: the report, and the lexicon when there were no errors."""

    report: Report
    lexicon: Lexicon | None
    generations: list[list[str]] | None
    """The graph's topological generations (the levels, unordered), None if it has a cycle."""
    seconds: dict[str, float]
    """Wall time of each phase: read, parse (YAML), models, graph, checks."""
    draft: Draft = field(repr=False)

    @property
    def graph(self) -> nx.DiGraph:
        """An edge from each description word to the word it describes (built on first use)."""
        return self.draft.graph


def read(
    paths: Iterable[PathLike] | None = None,
    *,
    motors: Collection[str] | None = None,
    require_motors: bool = True,
    dictionary: bool = False,
    max_bytes: int = MAX_FILE_BYTES,
    max_words: int = MAX_WORDS,
) -> Reading:
    """Parse and check lexicon files, finding every problem in one pass.

    ``motors`` are the motor programs the robot has (None accepts any); ``require_motors``
    False lets primitives leave their motor program out; ``dictionary`` True allows cycles
    (a real dictionary's words define each other); a file larger than ``max_bytes`` is refused
    (E014) before it is read, one with a section or a description of more than ``max_words``
    words as soon as it is found (E014).
    """
    files = lexicon_files(paths)
    phases = Phases()
    with paused_gc():
        parsed = [
            parse_file(path, shown, phases, max_bytes=max_bytes, max_words=max_words)
            for path, shown in files
        ]
        return _check(parsed, motors, require_motors, dictionary, phases)


def check_parsed(
    parsed: Sequence[ParsedFile],
    *,
    motors: Collection[str] | None = None,
    require_motors: bool = True,
    dictionary: bool = False,
) -> Reading:
    """``read`` for files already parsed (``kb.source.parse_text``, ``parse_file``): the
    lexicon-wide checks over them, in the order given.

    For a caller that holds the files' texts itself and parses again only the one that
    changed (the language server, with an editor's unsaved buffers); ``parsed`` is not changed.

    >>> from kb.source import parse_text
    >>> a = parse_text("primitives: {GRASP: grasp}", "a.yaml")
    >>> b = parse_text("words: {HOLD: GRASP and STOP}", "b.yaml")
    >>> print(check_parsed([a, b]).report.diagnostics[0].format())
    b.yaml:1:25: E004 undefined word 'STOP' in description of HOLD
        hint: define STOP under primitives: or words:
    """
    with paused_gc():
        return _check(list(parsed), motors, require_motors, dictionary, Phases())


def _check(
    parsed: list[ParsedFile],
    motors: Collection[str] | None,
    require_motors: bool,
    dictionary: bool,
    phases: Phases,
) -> Reading:
    with phases("graph"):
        draft = _draft(parsed, motors, require_motors, dictionary)
    with phases("checks"):
        report = _report(parsed, draft)
    lexicon = (
        Lexicon(sources=tuple(f.source for f in parsed), words=draft.words) if report.ok else None
    )
    return Reading(
        report=report,
        lexicon=lexicon,
        generations=draft.generations,
        seconds=phases.seconds,
        draft=draft,
    )


def _draft(
    parsed: list[ParsedFile],
    motors: Collection[str] | None,
    require_motors: bool,
    dictionary: bool,
) -> Draft:
    """All files' words in order, every declared name, each name's first definition, the levels."""
    words = tuple(word for file in parsed for word in file.words)
    declared: dict[str, WordKind] = parsed[0].declared if len(parsed) == 1 else {}
    if len(parsed) > 1:
        for file in parsed:
            for name, kind in file.declared.items():
                declared.setdefault(name, kind)
    first = {word.name: word for word in reversed(words)}
    return Draft(
        words=words,
        declared=declared,
        first=first,
        generations=generations(words, declared),
        motors=frozenset(motors) if motors is not None else None,
        dictionary=dictionary,
        require_motors=require_motors,
        incomplete=any(d.severity is Severity.ERROR for f in parsed for d in f.diagnostics),
    )


def _report(parsed: list[ParsedFile], draft: Draft) -> Report:
    """The files' own diagnostics and the lexicon-wide checks, in file and line order."""
    earlier = [d for file in parsed for d in file.diagnostics]
    where = Position(file=parsed[0].source.path, line=1, column=1)
    diagnostics = earlier + run_checks(draft, where)
    diagnostics.sort(key=lambda d: (d.position.file, d.position.line, d.position.column, d.code))
    return Report(
        files=tuple(file.source.path for file in parsed),
        words=len(draft.declared),
        diagnostics=tuple(diagnostics),
    )


def validate(
    paths: Iterable[PathLike] | None = None,
    *,
    motors: Collection[str] | None = None,
    require_motors: bool = True,
    dictionary: bool = False,
) -> Report:
    """Every problem in the lexicon at ``paths`` (the paper's lexicon if none).

    >>> validate().summary()
    '1 file, 14 words: no problems'
    """
    return read(paths, motors=motors, require_motors=require_motors, dictionary=dictionary).report


def load(
    paths: Iterable[PathLike] | None = None,
    *,
    motors: Collection[str] | None = None,
    require_motors: bool = True,
    max_expansion: int = MAX_EXPANSION,
) -> KnowledgeBase:
    """The knowledge base of a valid lexicon; raises ``LexiconError`` with every diagnostic.

    ``max_expansion`` is the longest flat sequence the base builds (``expand(w).sequence``).

    >>> base = load()
    >>> [len(level.words) for level in base.levels]
    [8, 3, 3]
    """
    reading = read(paths, motors=motors, require_motors=require_motors)
    return _knowledge_base(reading, max_expansion)


def loads(
    text: str,
    *,
    shown_as: str = "<string>",
    motors: Collection[str] | None = None,
    require_motors: bool = True,
    max_expansion: int = MAX_EXPANSION,
) -> KnowledgeBase:
    """``load`` for the text of one lexicon file."""
    phases = Phases()
    with paused_gc():
        parsed = [parse_text(text, shown_as, phases)]
        reading = _check(parsed, motors, require_motors, False, phases)
    return _knowledge_base(reading, max_expansion)


def load_dictionary(paths: Iterable[PathLike]) -> tuple[Lexicon, nx.DiGraph]:
    """A lexicon whose words may define each other in cycles, with its graph.

    Every other check still applies; raises ``LexiconError`` if any fails.
    """
    reading = read(paths, require_motors=False, dictionary=True)
    if reading.lexicon is None:
        raise LexiconError(reading.report)
    return reading.lexicon, reading.graph


def _knowledge_base(reading: Reading, max_expansion: int) -> KnowledgeBase:
    from kb.knowledge import KnowledgeBase

    if reading.lexicon is None:
        raise LexiconError(reading.report)
    return KnowledgeBase(reading.lexicon, reading.generations, max_expansion=max_expansion)
