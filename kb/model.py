"""The typed content of a lexicon: words, where they were written, and the lexicon itself."""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass, fields
from enum import StrEnum
from functools import cached_property
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, SkipValidation, StringConstraints, TypeAdapter
from pydantic.dataclasses import dataclass as pydantic_dataclass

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


WordName = Annotated[str, StringConstraints(pattern=NAME_PATTERN, max_length=1024)]
"""A word name as the lexicon format states it (the models below and ``kb.file_format``)."""
MotorName = Annotated[str, StringConstraints(min_length=1)]
"""A motor program's name (which ones a robot has is checked against the robot, E009)."""


@pydantic_dataclass(frozen=True, slots=True, kw_only=True)
class Word:
    """One word of a lexicon: a frozen pydantic dataclass with slots.

    The reader (``kb.source``) validates a file's words in one call (``WORDS``), so a big
    lexicon costs about what a plain dataclass does (and 300 bytes a word, where a
    ``BaseModel`` takes 1.3 KB); a word whose fields break the format is an error.

    >>> keep = Word(
    ...     name="KEEP", kind=WordKind.DEFINED, description=("GRASP", "STOP"),
    ...     file="lexicon.yaml", line=3, column=3,
    ... )
    >>> keep.description, str(keep.position)
    (('GRASP', 'STOP'), 'lexicon.yaml:3:3')
    >>> from pydantic import ValidationError
    >>> try:
    ...     Word(name="keep", kind="defined", file="x", line=1, column=1)
    ... except ValidationError as error:
    ...     print(error.errors()[0]["type"])
    string_pattern_mismatch
    """

    name: WordName
    kind: WordKind
    motor: MotorName | None = None
    """The motor program that grounds a primitive; ``None`` while it is still to be chosen."""
    description: tuple[WordName, ...] = ()
    """The words a defined word is made of, in the order they run on the robot."""
    gloss: str | None = None
    # Where the word is written: the reader's own figures, not what a user wrote, so not
    # validated again (a fifth of the validation's time at 100,000 words: 0.15 -> 0.12 s).
    file: SkipValidation[str]
    """The file the word is written in."""
    line: SkipValidation[int]
    """The line of the word's name (1-based)."""
    column: SkipValidation[int]
    """The column of the word's name (1-based)."""
    description_lines: SkipValidation[tuple[int, ...]] = ()
    """The line of each description word, in the word's file (empty if not known)."""
    description_columns: SkipValidation[tuple[int, ...]] = ()
    """The column of each description word (two flat tuples: a big lexicon has millions)."""

    @property
    def is_primitive(self) -> bool:
        return self.kind is _PRIMITIVE

    @property
    def position(self) -> Position:
        """Where the word's name is written (kept flat: a big lexicon has many)."""
        return Position(file=self.file, line=self.line, column=self.column)

    def moved(self, lines: int) -> Word:
        """The same word written ``lines`` lines lower (higher if negative).

        Its fields were validated when it was read, and moving it changes none but its lines:
        the copy is made slot by slot, not validated again (a third of the cost, which counts
        when an edit moves every word below it).
        """
        copy = object.__new__(Word)
        for name in _FIELDS:
            object.__setattr__(copy, name, getattr(self, name))
        object.__setattr__(copy, "line", self.line + lines)
        if self.description_lines:
            moved = tuple([line + lines for line in self.description_lines])
            object.__setattr__(copy, "description_lines", moved)
        return copy

    def description_position(self, index: int) -> Position:
        """The position of the ``index``-th description word (the word's own if not known)."""
        if not self.description_lines:
            return self.position
        line, column = self.description_lines[index], self.description_columns[index]
        return Position(file=self.file, line=line, column=column)


_FIELDS = tuple(field.name for field in fields(Word))
WORDS: TypeAdapter[list[Word]] = TypeAdapter(list[Word])
"""Validates a file's words in one call (``WORDS.validate_python(rows)``), from field dicts."""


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
