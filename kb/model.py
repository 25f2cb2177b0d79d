"""The typed content of a lexicon: words, where they were written, and the lexicon itself."""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass
from enum import StrEnum
from functools import cached_property

from pydantic import BaseModel, ConfigDict, Field

NAME_PATTERN = r"^[A-Z][A-Z0-9_]*$"
"""A word name: upper-case letters, digits and ``_``, starting with a letter (``STEP_2``)."""

NAME_RE = re.compile(r"^[A-Z][A-Z0-9_]*\Z")
"""``NAME_PATTERN`` for Python's ``re`` (whose ``$`` would let a trailing newline through)."""

_FROZEN = ConfigDict(frozen=True, extra="forbid")


class Position(BaseModel):
    """Where something was written: a file and a 1-based line and column."""

    model_config = _FROZEN

    file: str
    line: int = Field(ge=1)
    column: int = Field(ge=1)

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


class WordKind(StrEnum):
    """A primitive is grounded directly in a motor program; a defined word by a description."""

    PRIMITIVE = "primitive"
    DEFINED = "defined"


_PRIMITIVE = WordKind.PRIMITIVE  # a module constant: an enum member's lookup is ten times slower


@dataclass(frozen=True, slots=True, kw_only=True)
class Word:
    """One word of a lexicon.

    A frozen dataclass with slots rather than a pydantic model: a big lexicon has hundreds of
    thousands (about 300 bytes a word instead of 1.3 KB), and the reader (``kb.load``) has
    checked every field before it makes one.

    >>> keep = Word(
    ...     name="KEEP", kind=WordKind.DEFINED, description=("GRASP", "STOP"),
    ...     file="lexicon.yaml", line=3, column=3,
    ... )
    >>> keep.description, str(keep.position)
    (('GRASP', 'STOP'), 'lexicon.yaml:3:3')
    """

    name: str
    kind: WordKind
    motor: str | None = None
    """The motor program that grounds a primitive; ``None`` while it is still to be chosen."""
    description: tuple[str, ...] = ()
    """The words a defined word is made of, in the order they run on the robot."""
    gloss: str | None = None
    file: str
    """The file the word is written in."""
    line: int
    """The line of the word's name (1-based)."""
    column: int
    """The column of the word's name (1-based)."""
    description_lines: tuple[int, ...] = ()
    """The line of each description word, in the word's file (empty if not known)."""
    description_columns: tuple[int, ...] = ()
    """The column of each description word (two flat tuples: a big lexicon has millions)."""

    @property
    def is_primitive(self) -> bool:
        return self.kind is _PRIMITIVE

    @property
    def position(self) -> Position:
        """Where the word's name is written (kept flat: a big lexicon has many)."""
        return Position(file=self.file, line=self.line, column=self.column)

    def description_position(self, index: int) -> Position:
        """The position of the ``index``-th description word (the word's own if not known)."""
        if not self.description_lines:
            return self.position
        line, column = self.description_lines[index], self.description_columns[index]
        return Position(file=self.file, line=line, column=column)


@dataclass(frozen=True, slots=True)
class Source:
    """One lexicon file: its path and its optional ``name:`` and ``description:``."""

    path: str
    name: str | None = None
    description: str | None = None


@dataclass(frozen=True)
class Lexicon:
    """The words of one or more files, in declaration order (files in the order given)."""

    sources: tuple[Source, ...]
    words: tuple[Word, ...]

    @property
    def name(self) -> str:
        """The first ``name:`` given, else the first file's stem."""
        for source in self.sources:
            if source.name:
                return source.name
        return self.sources[0].path.rsplit("/", 1)[-1].rsplit(".", 1)[0] if self.sources else ""

    @cached_property
    def content_hash(self) -> str:
        """SHA-256 of what the network depends on: names, kinds, motors and descriptions in order.

        Glosses, file names and positions are left out, so moving or commenting a lexicon keeps
        its checkpoints usable; renaming, reordering or redefining a word does not.
        """
        content = [[w.name, w.kind.value, w.motor, list(w.description)] for w in self.words]
        blob = json.dumps(content, separators=(",", ":")).encode()
        return hashlib.sha256(blob).hexdigest()
