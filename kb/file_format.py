"""The lexicon file format as pydantic models: what editors check and complete (JSON Schema).

The reader (``kb.source``) walks YAML nodes itself, for positions and for every problem in one
run; these models describe the same format for tools outside groundwork: ``kb schema lexicon``
prints their JSON Schema, which the ``# yaml-language-server: $schema=…`` line at the top of a
lexicon hands to an editor. A test checks that every shipped lexicon passes both.

>>> sorted(LexiconFile.model_json_schema()["properties"])
['description', 'name', 'primitives', 'words']
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, StringConstraints

from kb.model import NAME_PATTERN

WordName = Annotated[str, StringConstraints(pattern=NAME_PATTERN, max_length=1024)]
MotorName = Annotated[str, StringConstraints(min_length=1)]
Description = Annotated[
    str,
    StringConstraints(pattern=r"^\s*[A-Z][A-Z0-9_]*(\s+and\s+[A-Z][A-Z0-9_]*)*\s*$"),
]


NAMES_ONLY = {"propertyNames": {"pattern": NAME_PATTERN, "maxLength": 1024}}
"""A section's keys are word names (pydantic states the pattern only for the values)."""


class _Entry(BaseModel):
    model_config = ConfigDict(extra="forbid")


class PrimitiveEntry(_Entry):
    """The long form of a primitive: its motor program and a gloss."""

    motor: MotorName | None = Field(
        None, description="the motor program the robot runs (e.g. grasp); none for a dictionary"
    )
    gloss: str | None = Field(None, description="what the word means, for people")


class WordEntry(_Entry):
    """The long form of a higher-order word: its description and a gloss."""

    is_: Description | list[WordName] = Field(
        alias="is", description="the words it is made of: 'GRASP and STOP' or [GRASP, STOP]"
    )
    gloss: str | None = Field(None, description="what the word means, for people")


class LexiconFile(_Entry):
    """One lexicon file: primitives grounded directly, words described by other words."""

    model_config = ConfigDict(extra="forbid", title="groundwork lexicon")

    name: str | None = Field(None, description="the lexicon's name")
    description: str | None = Field(None, description="what the lexicon is, for people")
    primitives: dict[WordName, MotorName | PrimitiveEntry | None] | None = Field(
        None,
        description="PUSH: push, or PUSH: {motor: push, gloss: ...}",
        json_schema_extra=NAMES_ONLY,
    )
    words: dict[WordName, Description | list[WordName] | WordEntry] | None = Field(
        None,
        description="KEEP: GRASP and STOP, or KEEP: {is: [GRASP, STOP], gloss: ...}",
        json_schema_extra=NAMES_ONLY,
    )
