"""The typed content of a lexicon: words, where they were written, and the lexicon itself."""

from __future__ import annotations

import hashlib
import json
import re
from enum import StrEnum
from functools import cached_property

from pydantic import BaseModel, ConfigDict, Field, model_validator

NAME_PATTERN = r"^[A-Z][A-Z0-9_]*$"
"""A word name: upper-case letters, digits and ``_``, starting with a letter (``STEP_2``)."""

NAME_RE = re.compile(NAME_PATTERN)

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


class Word(BaseModel):
    """One word of a lexicon.

    >>> keep = Word(
    ...     name="KEEP", kind="defined", description=("GRASP", "STOP"),
    ...     file="lexicon.yaml", line=3, column=3,
    ... )
    >>> keep.description, str(keep.position)
    (('GRASP', 'STOP'), 'lexicon.yaml:3:3')
    """

    model_config = _FROZEN

    name: str = Field(pattern=NAME_PATTERN)
    kind: WordKind
    motor: str | None = None
    """The motor program that grounds a primitive; ``None`` while it is still to be chosen."""
    description: tuple[str, ...] = ()
    """The words a defined word is made of, in the order they run on the robot."""
    gloss: str | None = None
    file: str
    """The file the word is written in."""
    line: int = Field(ge=1)
    """The line of the word's name (1-based)."""
    column: int = Field(ge=1)
    """The column of the word's name (1-based)."""
    description_lines: tuple[int, ...] = ()
    """The line of each description word, in the word's file (empty if not known)."""
    description_columns: tuple[int, ...] = ()
    """The column of each description word (two flat tuples: a big lexicon has millions)."""

    @model_validator(mode="after")
    def _kind_matches_content(self) -> Word:
        if self.kind is WordKind.PRIMITIVE and self.description:
            raise ValueError("a primitive has a motor program, not a description")
        if self.kind is WordKind.DEFINED and self.motor is not None:
            raise ValueError("a defined word has a description, not a motor program")
        given = (len(self.description_lines), len(self.description_columns))
        if any(given) and given != (len(self.description),) * 2:
            raise ValueError("give one line and one column per description word, or none")
        return self

    @property
    def is_primitive(self) -> bool:
        return self.kind is WordKind.PRIMITIVE

    @property
    def position(self) -> Position:
        """Where the word's name is written (kept flat in the model: a big lexicon has many)."""
        return Position(file=self.file, line=self.line, column=self.column)

    def description_position(self, index: int) -> Position:
        """The position of the ``index``-th description word (the word's own if not known)."""
        if not self.description_lines:
            return self.position
        line, column = self.description_lines[index], self.description_columns[index]
        return Position(file=self.file, line=line, column=column)


class Source(BaseModel):
    """One lexicon file: its path and its optional ``name:`` and ``description:``."""

    model_config = _FROZEN

    path: str
    name: str | None = None
    description: str | None = None


class Lexicon(BaseModel):
    """The words of one or more files, in declaration order (files in sorted order)."""

    model_config = ConfigDict(frozen=True, extra="forbid", ignored_types=(cached_property,))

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
