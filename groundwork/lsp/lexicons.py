"""The lexicons of the open files, read and checked by kb as ``kb validate DIR`` reads them.

A file's lexicon is every ``*.yaml``/``*.yml`` file of its directory (``kb.load.lexicon_files``),
with the editor's open buffers in place of what is on disk. Each file is parsed again only when
its text (or, on disk, its size and time) changed, and then only the entries whose lines
changed (``kb.reread``); the lexicon-wide checks then run over all of them
(``kb.load.check_parsed``). Each file's last parse without errors is kept: while a file is
half-typed, the words it lost are still served from it (definitions, hovers, completion).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field
from pygls.workspace import PositionCodec

from groundwork.errors import InputError
from groundwork.files import read_bytes
from groundwork.lsp.text import Text
from groundwork.yamlread import decode
from kb.diagnostics import Severity
from kb.errors import UsageError
from kb.knowledge import KnowledgeBase
from kb.load import LEXICON_SUFFIXES, Reading, check_parsed, lexicon_files
from kb.model import Lexicon, Word
from kb.performance import paused_gc
from kb.reread import reparse
from kb.source import MAX_FILE_BYTES, ParsedFile, parse_file, parse_text
from sim.names import MOTOR_PROGRAM_NAMES


class Settings(BaseModel):
    """How lexicons are checked and shown: the client's ``initializationOptions``."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, populate_by_name=True)

    no_motors: bool = Field(False, alias="noMotors")
    """As ``kb validate --no-motors``: a primitive may leave its motor program out."""
    dictionary: bool = False
    """As ``kb validate --dictionary``: words may define each other in cycles."""
    expansion_limit: int = Field(100, alias="expansionLimit", ge=1, le=100_000)
    """The primitives of an expansion a hover lists (the whole size is always given)."""


@dataclass(frozen=True)
class Occurrence:
    """Where a word's name is written: its definition, or a use in a description."""

    file: str
    line: int
    column: int
    definition: bool


@dataclass
class FileParse:
    """One file of a lexicon as kb parsed it, and the text it parsed (None if unreadable)."""

    file: str
    stamp: object
    """What the parse was made from: an open buffer's text, or a file's size and time."""
    parsed: ParsedFile
    text: Text | None

    @property
    def broken(self) -> bool:
        """Whether the file's own reading found an error (some entry may not have been read)."""
        return any(d.severity is Severity.ERROR for d in self.parsed.diagnostics)


def grounded(words: Iterable[Word]) -> list[Word]:
    """The first definition of each name whose expansion reaches primitives only through
    defined words (none on a cycle, none above an undefined name), in declaration order: the
    part of a lexicon with errors that still has levels and expansions.

    >>> from kb.source import parse_text
    >>> text = "primitives: {GRASP: grasp}\\nwords: {KEEP: GRASP, BAD: OOPS, WORSE: BAD}"
    >>> [w.name for w in grounded(parse_text(text, "x.yaml").words)]
    ['GRASP', 'KEEP']
    """
    first: dict[str, Word] = {}
    for word in words:
        first.setdefault(word.name, word)
    waiting: dict[str, int] = {}
    users: dict[str, list[str]] = {}
    ready: list[str] = []
    for word in first.values():
        needs = set(word.description)
        if not needs.issubset(first):
            continue
        waiting[word.name] = len(needs)
        if not needs:
            ready.append(word.name)
        for used in needs:
            users.setdefault(used, []).append(word.name)
    sound: set[str] = set()
    while ready:
        name = ready.pop()
        sound.add(name)
        for user in users.get(name, ()):
            if user in waiting:
                waiting[user] -= 1
                if not waiting[user]:
                    ready.append(user)
    return [word for word in first.values() if word.name in sound]


class LiveLexicon:
    """The lexicon of one directory (or of one buffer that is no file), kept checked."""

    def __init__(self, root: Path | None, key: str) -> None:
        self.root = root
        self.key = key
        """The directory's path, or the buffer's URI when it is no file."""
        self.listing: list[str] | None = None
        """The directory's lexicon files as ``kb validate DIR`` lists them (None: list again)."""
        self.files: dict[str, FileParse] = {}
        self.good: dict[str, ParsedFile] = {}
        """Each file's last parse without errors of its own."""
        self.reading: Reading | None = None

    def contains(self, file: str) -> bool:
        """Whether ``file`` is one of this lexicon's files (at any depth, as ``kb validate``)."""
        if self.root is None:
            return file == self.key
        path = Path(file)
        return path.parent == self.root or (
            path.suffix in LEXICON_SUFFIXES and self.root in path.parents
        )

    def opened_by(self, file: str) -> bool:
        """Whether an open ``file`` keeps this lexicon live: it is the lexicon of its directory."""
        return file == self.key if self.root is None else Path(file).parent == self.root

    # -- checking ------------------------------------------------------------------------------

    def check(self, buffers: Mapping[str, str], settings: Settings, codec: PositionCodec) -> None:
        """Parse what changed, then run kb's checks over the whole lexicon."""
        files: dict[str, FileParse] = {}
        with paused_gc():  # as kb reads: a parse makes many objects and frees none
            for file in self._file_names(buffers):
                parse = self._parse(file, buffers.get(file), codec)
                if parse is not None:
                    files[file] = parse
                    if not parse.broken:
                        self.good[file] = parse.parsed
        self.files = files
        self.good = {file: parsed for file, parsed in self.good.items() if file in files}
        self.reading = check_parsed(
            [parse.parsed for parse in files.values()],
            motors=None if settings.no_motors else MOTOR_PROGRAM_NAMES,
            require_motors=not settings.no_motors,
            dictionary=settings.dictionary,
        )
        for derived in ("words", "declared", "base"):  # the cached properties of the previous check
            self.__dict__.pop(derived, None)

    def _file_names(self, buffers: Mapping[str, str]) -> list[str]:
        if self.root is None:
            return [self.key]
        if self.listing is None:
            try:
                self.listing = [str(path) for path, _ in lexicon_files([self.root])]
            except UsageError:  # no lexicon file on disk yet: only the open buffers
                self.listing = []
        names = set(self.listing).union(file for file in buffers if self.contains(file))
        return sorted(names, key=Path)

    def _parse(self, file: str, buffer: str | None, codec: PositionCodec) -> FileParse | None:
        """The file's parse, the cached one if its text did not change; None if it is gone."""
        known = self.files.get(file)
        if buffer is not None:
            if known is not None and known.stamp == buffer:
                return known
            return FileParse(file, buffer, _read(known, buffer, file), Text(buffer, codec))
        path = Path(file)
        try:
            status = path.stat()
        except FileNotFoundError:
            return None
        except OSError:
            status = None
        stamp = (status.st_mtime_ns, status.st_size) if status is not None else None
        if known is not None and stamp is not None and known.stamp == stamp:
            return known
        try:
            text, _ = decode(read_bytes(path, limit=MAX_FILE_BYTES))
        except InputError:
            text = None
        if text is None:  # kb says why: unreadable, too large, not UTF-8
            return FileParse(file, stamp, parse_file(path, file), None)
        return FileParse(file, stamp, _read(known, text, file), Text(text, codec))

    # -- what the features ask -----------------------------------------------------------------

    @cached_property
    def words(self) -> tuple[Word, ...]:
        """Every word parsed, each file's words lost to a half-typed entry taken from its last
        good parse (at the positions they had then)."""
        found: list[Word] = []
        for file, parse in self.files.items():
            found.extend(parse.parsed.words)
            good = self.good.get(file)
            if good is not None and good is not parse.parsed:
                have = {word.name for word in parse.parsed.words}
                found.extend(word for word in good.words if word.name not in have)
        return tuple(found)

    @cached_property
    def base(self) -> KnowledgeBase:
        """The knowledge base of the words that have levels (all of them when kb finds no
        error), for levels and expansions."""
        sources = tuple(parse.parsed.source for parse in self.files.values())
        return KnowledgeBase(Lexicon(sources=sources, words=tuple(grounded(self.words))))

    def definitions(self, name: str) -> list[Word]:
        """Every definition of ``name`` (two when it is defined twice)."""
        return [word for word in self.words if word.name == name]

    @cached_property
    def declared(self) -> dict[str, Word]:
        """Each name's first definition."""
        first: dict[str, Word] = {}
        for word in self.words:
            first.setdefault(word.name, word)
        return first

    def text(self, file: str) -> Text | None:
        parse = self.files.get(file)
        return parse.text if parse is not None else None

    def broken_file(self) -> FileParse | None:
        """The first file whose reading found an error of its own, if any."""
        return next((parse for parse in self.files.values() if parse.broken), None)

    def occurrences(self, name: str) -> Iterator[Occurrence]:
        """Every place ``name`` is written in the files as they are now: its definitions and
        its uses in descriptions, each at the name itself."""
        for file, parse in self.files.items():
            text = parse.text
            if text is None:
                continue
            for word in parse.parsed.words:
                if word.name == name:
                    at = text.find_name(name, word.line, word.column)
                    if at is not None:
                        yield Occurrence(file, *at, definition=True)
                if name not in word.description:
                    continue
                after = (0, 0)
                for index, used in enumerate(word.description):
                    if used != name:
                        continue
                    where = word.description_position(index)
                    line, column = max((where.line, where.column), after)
                    at = text.find_name(name, line, column)
                    if at is not None:
                        yield Occurrence(file, *at, definition=False)
                        after = (at[0], at[1] + len(name))


def _read(known: FileParse | None, text: str, file: str) -> ParsedFile:
    """The parse of ``text``: only the entries that changed read again when the last parse of
    the file came from a text (``kb.reread``), as one an editor types is."""
    if known is not None and known.text is not None:
        return reparse(known.parsed, known.text.source, text)
    return parse_text(text, file, outline=True)


class Lexicons:
    """Every live lexicon, by its directory (or its buffer's URI)."""

    def __init__(self) -> None:
        self.live: dict[str, LiveLexicon] = {}

    def of(self, file: str, is_path: bool) -> LiveLexicon:
        """The lexicon of ``file``'s directory (of the buffer alone when it is no file)."""
        root = Path(file).parent if is_path else None
        key = str(root) if root is not None else file
        if key not in self.live:
            self.live[key] = LiveLexicon(root, key)
        return self.live[key]

    def containing(self, file: str) -> list[LiveLexicon]:
        """The live lexicons ``file`` is part of."""
        return [lexicon for lexicon in self.live.values() if lexicon.contains(file)]

    def owner(self, file: str) -> LiveLexicon | None:
        """The lexicon that reports on ``file``: of the deepest directory holding it."""
        holding = self.containing(file)
        return max(holding, key=lambda lexicon: len(lexicon.key)) if holding else None
