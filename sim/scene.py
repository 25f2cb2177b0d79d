"""What stands in front of the robot: a table and the objects on it (or on each other, or on the
floor), read from YAML.

Coordinates are the world's, in metres: the robot sits at the origin facing +x, +y is its left,
z is up. A scene file gives any subset of the fields below; the rest keep their defaults::

    table: {height: 0.55, near_edge: 0.12, size: [0.5, 0.8], thickness: 0.03}
    object:
      shape: cube            # cube, sphere (or ball), cylinder or box
      size: 0.05             # edge or diameter
      mass: 0.1
      colour: [0.85, 0.1, 0.1, 1]
      friction: 0.8
      region: {x: [0.24, 0.28], y: [-0.16, -0.10]}   # where a seed may place it
      position: [0.26, -0.13]                       # or exactly here (no randomness)
    viewer: [1.0, 0.0, 1.05]   # the eyes of the person the robot's face is for

or, for several objects, ``objects:``, a list of the same, each with a unique ``name:`` and
where it rests, ``on:`` another object's name or ``floor`` (default: the table)::

    objects:
      - {name: box, shape: box, sizes: [0.12, 0.1, 0.04], position: [0.26, -0.13]}
      - {name: red, on: box}                      # centred on the box unless given a position
      - {name: can, shape: cylinder, size: 0.05, height: 0.1, position: [0.28, 0.05]}

The words act on one object (``kb run --object NAME``; default: the first listed). Every number
is finite and physical: the table 0.2 to 1.2 m high, its near edge 0 to 1 m away, 0.1 to 2 m
long and wide, its top at most 0.2 m thick; an object 0.01 to 0.12 m across (a cylinder up to
0.3 m high, a box's sides up to 0.4 m), at most 200 kg (heavy enough for no hand to lift),
friction 0 to 5, colour channels 0 to 1, and an object on the table placed on its top. A key
given twice is an error, and every problem is reported at once.

``object: null`` (or ``objects: []``) leaves the table empty. Nothing here imports PyBullet.
"""

from __future__ import annotations

from collections.abc import Sequence
from graphlib import CycleError, TopologicalSorter
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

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


Side = Annotated[float, Field(gt=0.01, le=0.4)]
"""A box's extent along one axis: 1 to 40 cm."""

Point = tuple[float, float, float]

FLOOR = "floor"
"""What ``on:`` says of an object standing on the floor."""

SINGLE = "object"
"""The name of the object of the one-object form (``object:``)."""


class SceneObject(_Frozen):
    """An object in the scene, resting on the table, the floor or another object."""

    name: str | None = Field(
        None,
        pattern=r"^[A-Za-z][A-Za-z0-9_-]*$",
        description="what kb run --object and the other objects' on: call it",
    )
    shape: Literal["cube", "sphere", "ball", "cylinder", "box"] = "cube"
    size: float = Field(
        0.05, gt=0.01, le=0.12, description="edge of a cube, diameter of a sphere or cylinder (m)"
    )
    height: float | None = Field(
        None, gt=0.01, le=0.3, description="a cylinder's height (m; default: its diameter)"
    )
    sizes: tuple[Side, Side, Side] | None = Field(
        None, description="a box's extent along x, y and z (m)"
    )
    mass: float = Field(0.1, gt=0.0, le=200.0, description="kg")
    colour: tuple[Unit, Unit, Unit, Unit] = Field(
        (0.85, 0.1, 0.1, 1.0), description="red, green, blue, alpha"
    )
    friction: float = Field(0.8, ge=0.0, le=5.0, description="Coulomb coefficient")
    region: Region = Region()
    position: Pair | None = Field(
        None, description="(x, y) of its centre (m); on another object, default: that one's"
    )
    on: str | None = Field(None, description="another object's name, or floor (default: the table)")

    @field_validator("shape", mode="before")
    @classmethod
    def _ball_is_sphere(cls, shape: object) -> object:
        return "sphere" if shape == "ball" else shape

    @model_validator(mode="after")
    def _sizes_fit_shape(self) -> SceneObject:
        if self.height is not None and self.shape != "cylinder":
            raise ValueError(f"height is a cylinder's; a {self.shape} has size only")
        if self.shape == "box" and self.sizes is None:
            raise ValueError("a box gives its three sizes: sizes: [x, y, z]")
        if self.shape == "box" and "size" in self.model_fields_set:
            raise ValueError("a box gives sizes: [x, y, z], not size")
        if self.shape != "box" and self.sizes is not None:
            raise ValueError(f"sizes is a box's; a {self.shape} has size")
        return self

    @property
    def extents(self) -> Point:
        """Its full extent along x, y and z (m), as it is built."""
        if self.sizes is not None:
            return self.sizes
        return (self.size, self.size, self.height or self.size)

    @property
    def width(self) -> float:
        """What the hand closes across (m): the size, or a box's narrower horizontal side."""
        return min(self.extents[:2])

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
    """A table, the objects on it, and the person across the table the robot's face is for."""

    table: Table = Table()
    object: SceneObject | None = Field(
        SceneObject(), description="the one object (or give objects:, a list)"
    )
    objects: tuple[SceneObject, ...] | None = Field(
        None, description="several objects, each with a unique name (instead of object:)"
    )
    viewer: tuple[float, float, float] = Field(
        (1.0, 0.0, 1.05), description="the eyes of the person across the table (m)"
    )

    @field_validator("objects")
    @classmethod
    def _named_and_supported(
        cls, objects: tuple[SceneObject, ...] | None
    ) -> tuple[SceneObject, ...] | None:
        if objects is None:
            return None
        seen: dict[str, int] = {}
        for index, spec in enumerate(objects):
            if spec.name is None:
                raise ValueError(f"objects[{index}] has no name: (each object needs one)")
            if spec.name == FLOOR:
                raise ValueError(f"objects[{index}]: {FLOOR!r} names the floor, not an object")
            if spec.name in seen:
                raise ValueError(
                    f"objects[{index}]: the name {spec.name!r} is given twice"
                    f" (first at objects[{seen[spec.name]}]); each object's name is its own"
                )
            seen[spec.name] = index
        for index, spec in enumerate(objects):
            if spec.on not in (None, FLOOR, *seen):
                raise ValueError(
                    f"objects[{index}] ({spec.name}) is on: {spec.on!r}, which is no object of"
                    f" the scene (its objects: {', '.join(seen)}; or floor, or leave on: out"
                    " for the table)"
                )
        _stacking_order(objects)
        return objects

    @model_validator(mode="after")
    def _on_the_table_top(self) -> Scene:
        if {"object", "objects"} <= self.model_fields_set and self.objects is not None:
            raise ValueError("give either object: (one object) or objects: (a list), not both")
        if self.object is not None and self.object.on is not None and self.objects is None:
            raise ValueError("on: says where one of several objects rests: use objects:")
        for spec in self.placed:
            if spec.on is not None:
                continue
            region = spec.region
            corners = [(x, y) for x in region.x for y in region.y]
            if spec.position is not None:
                corners = [spec.position]
            if not all(self.table.covers(x, y) for x, y in corners):
                what = "the object" if spec.name == SINGLE else f"the object {spec.name!r}"
                raise ValueError(f"{what}'s position or region lies outside the table top")
        return self

    @property
    def placed(self) -> tuple[SceneObject, ...]:
        """Every object of the scene in the file's order, each with its name (the one
        object of ``object:`` is named ``object``)."""
        if self.objects is not None:
            return self.objects
        if self.object is None:
            return ()
        return (self.object.model_copy(update={"name": self.object.name or SINGLE}),)

    @property
    def names(self) -> tuple[str, ...]:
        """The objects' names, in the file's order."""
        return tuple(str(spec.name) for spec in self.placed)

    def named(self, name: str | None) -> SceneObject | None:
        """The object the words act on: the one called ``name`` (None: the first; None if
        the table is empty). Raises ``SceneError`` for a name the scene has no object of."""
        placed = self.placed
        if name is None:
            return placed[0] if placed else None
        for spec in placed:
            if spec.name == name:
                return spec
        from sim.errors import SceneError

        known = ", ".join(self.names) or "none: the table is empty"
        raise SceneError(f"the scene has no object {name!r} (its objects: {known})")

    def without_objects(self) -> Scene:
        """The same table and viewer, nothing on the table."""
        return self.model_copy(update={"object": None, "objects": None})

    def arrange(self, seed: int | None) -> dict[str, Point]:
        """Where each object starts, by name: its centre (x, y, z) resting on what it is
        on, (x, y) drawn from ``numpy.random.default_rng(seed)`` in the file's order for
        those without a position (an object on another takes that one's (x, y)).

        >>> scene = Scene(objects=(SceneObject(name="box", shape="box", sizes=(0.1, 0.1, 0.04)),
        ...                        SceneObject(name="cube", on="box")))
        >>> [round(z, 3) for *_, z in scene.arrange(0).values()]
        [0.57, 0.615]
        """
        rng = np.random.default_rng(seed)
        spots = {
            str(spec.name): spec.place(rng)
            for spec in self.placed
            if spec.on in (None, FLOOR) or spec.position is not None
        }
        starts: dict[str, Point] = {}
        for spec in _stacking_order(self.placed):
            name, height = str(spec.name), spec.extents[2]
            if spec.on is None:
                x, y, bottom = *spots[name], self.table.height
            elif spec.on == FLOOR:
                x, y, bottom = *spots[name], 0.0
            else:
                below = self.named(spec.on)
                assert below is not None
                support = starts[spec.on]
                x, y = spots.get(name, support[:2])
                bottom = support[2] + below.extents[2] / 2
            starts[name] = (float(x), float(y), bottom + height / 2)
        return {name: starts[name] for name in self.names}


def _stacking_order(objects: Sequence[SceneObject]) -> list[SceneObject]:
    """The objects, each after the one it rests on; a ``ValueError`` for a cycle of ``on:``."""
    by_name = {spec.name: spec for spec in objects}
    supports = {spec.name: [spec.on] if spec.on in by_name else [] for spec in objects}
    try:
        return [by_name[name] for name in TopologicalSorter(supports).static_order()]
    except CycleError as error:  # its path runs from support to what rests on it
        loop = reversed(error.args[1])
        raise ValueError(
            f"the objects rest on each other in a circle: {' on '.join(map(str, loop))}"
            " (one of them must rest on the table or the floor)"
        ) from None


def load_scene(path: Path) -> Scene:
    """The scene in a YAML file, read by the strict reader (``groundwork.yamlmodel``).

    Raises ``InputError`` for a file that cannot be read, ``YamlError`` listing every problem
    with its line and column: bad YAML, a repeated key, a tag, an unknown field (with a
    did-you-mean), a value out of its range.
    """
    return load_model(path, Scene)
