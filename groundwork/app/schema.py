"""JSON Schemas of the files people write by hand, from the pydantic models that define them.

>>> schema = json_schema("config")
>>> schema["title"], "learning_rate" in schema["properties"]
('TrainingConfig', True)
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel

from groundwork.registry import Registry

SCHEMAS = Registry(
    "schema",
    {
        "lexicon": "kb.file_format:LexiconFile",
        "scene": "sim.scene:Scene",
        "config": "net.config:TrainingConfig",
        "objects": "kb.objects:ObjectsFile",
    },
)
"""File kind -> the pydantic model of its format."""

SCHEMA_URI = "https://json-schema.org/draft/2020-12/schema"


def json_schema(kind: str) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a ``kind`` of file: lexicon, scene, config, …"""
    model: type[BaseModel] = SCHEMAS.load(kind)
    return {"$schema": SCHEMA_URI, **model.model_json_schema(by_alias=True)}
