"""From paths to a checked lexicon: ``validate`` reports, ``load`` returns a knowledge base."""

from __future__ import annotations

from collections.abc import Collection, Iterable
from dataclasses import dataclass
from pathlib import Path

import networkx as nx

from kb.checks import Draft, build_graph, generations, run_checks
from kb.diagnostics import Report, Severity
from kb.errors import LexiconError, UsageError
from kb.knowledge import KnowledgeBase
from kb.model import Lexicon, Position, Word, WordKind
from kb.performance import Phases, paused_gc
from kb.source import ParsedFile, parse_file, parse_text

LEXICON_SUFFIXES = (".yaml", ".yml")
SHIPPED_LEXICON_NAME = "stramandinoli2011.yaml"

PathLike = str | Path


def shipped_lexicon_dir() -> Path:
    """The ``lexicon/`` directory: inside the installed package, or beside it in a checkout."""
    installed = Path(__file__).with_name("lexicon")
    return installed if installed.is_dir() else Path(__file__).parents[1] / "lexicon"


def default_lexicon() -> Path:
    """The paper's lexicon, used whenever no path is given."""
    return shipped_lexicon_dir() / SHIPPED_LEXICON_NAME


def lexicon_files(paths: Iterable[PathLike] | None = None) -> list[tuple[Path, str]]:
    """Each lexicon file with the path diagnostics show for it.

    A directory contributes its ``*.yaml`` and ``*.yml`` files at any depth, in sorted order.
    Raises ``UsageError`` for a path that does not exist or a directory with no lexicon files.
    """
    given = [Path(p) for p in paths] if paths else [default_lexicon()]
    files: list[tuple[Path, str]] = []
    for path in given:
        if path.is_dir():
            found = sorted(
                p for p in path.rglob("*") if p.suffix in LEXICON_SUFFIXES and p.is_file()
            )
            if not found:
                raise UsageError(f"{path}: no lexicon files (*.yaml, *.yml) in this directory")
            files.extend((p, str(p)) for p in found)
        elif path.exists():
            files.append((path, str(path)))
        else:
            raise UsageError(f"{path}: no such file or directory")
    return files


@dataclass(frozen=True)
class Reading:
    """A validation run: the report, and the lexicon and graph when there were no errors."""

    report: Report
    lexicon: Lexicon | None
    graph: nx.DiGraph
    generations: list[list[str]] | None
    """The graph's topological generations (the levels, unordered), None if it has a cycle."""
    seconds: dict[str, float]
    """Wall time of each phase: read, parse (YAML), models, graph, checks."""


def read(
    paths: Iterable[PathLike] | None = None,
    *,
    motors: Collection[str] | None = None,
    require_motors: bool = True,
    dictionary: bool = False,
) -> Reading:
    """Parse and check lexicon files, finding every problem in one pass.

    ``motors`` are the motor programs the robot has (None accepts any); ``require_motors``
    False lets primitives leave their motor program out; ``dictionary`` True allows cycles
    (a real dictionary's words define each other).
    """
    files = lexicon_files(paths)
    phases = Phases()
    with paused_gc():
        parsed = [parse_file(path, shown, phases) for path, shown in files]
        return _check(parsed, motors, require_motors, dictionary, phases)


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
        graph=draft.graph,
        generations=draft.generations,
        seconds=phases.seconds,
    )


def _draft(
    parsed: list[ParsedFile],
    motors: Collection[str] | None,
    require_motors: bool,
    dictionary: bool,
) -> Draft:
    """All files' words in order, every declared name, each name's first definition, the graph."""
    words = tuple(word for file in parsed for word in file.words)
    declared: dict[str, WordKind] = {}
    for file in parsed:
        for name, kind in file.declared.items():
            declared.setdefault(name, kind)
    first: dict[str, Word] = {}
    for word in words:
        first.setdefault(word.name, word)
    graph = build_graph(words, declared)
    return Draft(
        words=words,
        declared=declared,
        first=first,
        graph=graph,
        generations=generations(graph),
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
) -> KnowledgeBase:
    """The knowledge base of a valid lexicon; raises ``LexiconError`` with every diagnostic.

    >>> base = load()
    >>> [len(level.words) for level in base.levels]
    [8, 3, 3]
    """
    return _knowledge_base(read(paths, motors=motors, require_motors=require_motors))


def loads(
    text: str,
    *,
    shown_as: str = "<string>",
    motors: Collection[str] | None = None,
    require_motors: bool = True,
) -> KnowledgeBase:
    """``load`` for the text of one lexicon file."""
    phases = Phases()
    with paused_gc():
        parsed = [parse_text(text, shown_as, phases)]
        return _knowledge_base(_check(parsed, motors, require_motors, False, phases))


def load_dictionary(paths: Iterable[PathLike]) -> tuple[Lexicon, nx.DiGraph]:
    """A lexicon whose words may define each other in cycles, with its graph.

    Every other check still applies; raises ``LexiconError`` if any fails.
    """
    reading = read(paths, require_motors=False, dictionary=True)
    if reading.lexicon is None:
        raise LexiconError(reading.report)
    return reading.lexicon, reading.graph


def _knowledge_base(reading: Reading) -> KnowledgeBase:
    if reading.lexicon is None:
        raise LexiconError(reading.report)
    return KnowledgeBase(reading.lexicon, reading.graph, reading.generations)
