"""What stands in front of the robot: a table and (usually) one object, read from YAML.

Coordinates are the world's, in metres: the robot sits at the origin facing +x, +y is its left,
z is up. A scene file gives any subset of the fields below; the rest keep their defaults::

    table: {height: 0.55, near_edge: 0.12, size: [0.5, 0.8], thickness: 0.03}
    object:
      shape: cube            # cube, sphere or cylinder
      size: 0.05             # edge or diameter
      mass: 0.1
      colour: [0.85, 0.1, 0.1, 1]
      friction: 0.8
      region: {x: [0.24, 0.28], y: [-0.16, -0.10]}   # where a seed may place it
      position: [0.26, -0.13]                       # or exactly here (no randomness)
    viewer: [1.0, 0.0, 1.05]   # the eyes of the person the robot's face is for

Every number is finite and physical: the table 0.2 to 1.2 m high, its near edge 0 to 1 m away,
0.1 to 2 m long and wide, its top at most 0.2 m thick; the object 0.01 to 0.12 m across,
at most 200 kg (heavy enough for no hand to lift), friction 0 to 5, colour channels 0 to 1,
and where it may be placed on the table top. A key given twice is an error, and every problem
is reported at once.

``object: null`` leaves the table empty. Nothing here imports PyBullet.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from groundwork.yamlmodel import load_model

Pair = tuple[float, float]
Extent = Annotated[float, Field(ge=0.1, le=2.0)]
"""A table's length or width: 0.1 to 2 m."""
Unit = Annotated[float, Field(ge=0.0, le=1.0)]
"""A colour channel: 0 to 1."""


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class Table(_Frozen):
    """A table top in front of the robot; its edge nearest the robot is at ``near_edge``."""

    height: float = Field(0.55, gt=0.2, lt=1.2, description="top surface above the floor (m)")
    near_edge: float = Field(
        0.12, ge=0.0, le=1.0, description="x of the edge nearest the robot (m)"
    )
    size: tuple[Extent, Extent] = Field((0.5, 0.8), description="extent along x and y (m)")
    thickness: float = Field(0.03, gt=0.0, le=0.2, description="of the top slab (m)")

    @property
    def centre(self) -> tuple[float, float, float]:
        """The centre of the table top slab."""
        return (self.near_edge + self.size[0] / 2, 0.0, self.height - self.thickness / 2)

    def covers(self, x: float, y: float) -> bool:
        """Whether the point (x, y) is above the table top.

        >>> Table().covers(0.3, 0.0), Table().covers(0.05, 0.0)
        (True, False)
        """
        return self.near_edge <= x <= self.near_edge + self.size[0] and abs(y) <= self.size[1] / 2


class Region(_Frozen):
    """A rectangle on the table where a seed may place the object."""

    x: Pair = (0.24, 0.28)
    y: Pair = (-0.16, -0.10)

    @model_validator(mode="after")
    def _ordered(self) -> Region:
        if self.x[0] > self.x[1] or self.y[0] > self.y[1]:
            raise ValueError("each range of the region is [low, high]")
        return self


class SceneObject(_Frozen):
    """The object the robot acts on."""

    shape: Literal["cube", "sphere", "cylinder"] = "cube"
    size: float = Field(0.05, gt=0.01, le=0.12, description="edge or diameter (m)")
    mass: float = Field(0.1, gt=0.0, le=200.0, description="kg")
    colour: tuple[Unit, Unit, Unit, Unit] = Field(
        (0.85, 0.1, 0.1, 1.0), description="red, green, blue, alpha"
    )
    friction: float = Field(0.8, ge=0.0, le=5.0, description="Coulomb coefficient")
    region: Region = Region()
    position: Pair | None = None

    def place(self, rng: np.random.Generator) -> Pair:
        """Where the object starts: ``position`` if given, else uniform in ``region``.

        >>> obj = SceneObject()
        >>> obj.place(np.random.default_rng(0)) == obj.place(np.random.default_rng(0))
        True
        """
        if self.position is not None:
            return self.position
        x, y = rng.uniform(
            (self.region.x[0], self.region.y[0]), (self.region.x[1], self.region.y[1])
        )
        return (float(x), float(y))


class Scene(_Frozen):
    """A table, at most one object, and the person across the table the robot's face is for."""

    table: Table = Table()
    object: SceneObject | None = SceneObject()
    viewer: tuple[float, float, float] = Field(
        (1.0, 0.0, 1.05), description="the eyes of the person across the table (m)"
    )

    @model_validator(mode="after")
    def _object_on_table(self) -> Scene:
        if self.object is not None:
            region = self.object.region
            corners = [(x, y) for x in region.x for y in region.y]
            if self.object.position is not None:
                corners = [self.object.position]
            if not all(self.table.covers(x, y) for x, y in corners):
                raise ValueError("the object's position or region lies outside the table top")
        return self


def load_scene(path: Path) -> Scene:
    """The scene in a YAML file, read by the strict reader (``groundwork.yamlmodel``).

    Raises ``InputError`` for a file that cannot be read, ``YamlError`` listing every problem
    with its line and column: bad YAML, a repeated key, a tag, an unknown field (with a
    did-you-mean), a value out of its range.
    """
    return load_model(path, Scene)
