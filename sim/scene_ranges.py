"""Randomised scenes: the object's place, size, mass, friction and shape drawn for each seed
from documented ranges, for success rates measured over many episodes (``kb evaluate``).

A scene ranges file (``kb evaluate --scenes FILE``) gives any subset of these fields; the rest
keep the defaults shown (the default distribution)::

    table: {height: 0.55, near_edge: 0.12, size: [0.5, 0.8]}   # fixed, as in a scene file
    viewer: [1.0, 0.0, 1.05]                                   # fixed
    object:
      shapes: [cube]                    # one drawn with equal chances
      size: [0.04, 0.06]                # m, edge or diameter, uniform
      mass: [0.05, 0.25]                # kg, uniform
      friction: [0.6, 1.0]              # Coulomb coefficient, uniform
      region: {x: [0.24, 0.28], y: [-0.16, -0.10]}   # the object's place, uniform
      colour: [0.85, 0.1, 0.1, 1]

With ``clutter`` (``kb evaluate --clutter N``) the scene of seed k is the same scene with N
more objects around the object acted on (:data:`CLUTTER`: cubes and cans, 3 to 6 cm, on the
table within the arm's reach, each side at least ``CLUTTER_GAP`` from every other object's),
drawn from ``numpy.random.default_rng([k, 1])`` so that the object acted on is the same.

Each range is [low, high] (equal ends fix the value) and stays within what a scene allows
(:class:`sim.scene.SceneObject`). The default region is within iCub's reach for every word:
the arm reaches above an object near the body, and the far end of a push, with the torso
leaning (:meth:`sim.kinematics.Kinematics.leaning`) where the arm alone falls short.
Seed k draws the same scene whatever else is drawn, on every machine:
``numpy.random.default_rng(k)``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from sim.scene import Region, Scene, SceneObject, Table, Unit, _Frozen

Shape = Literal["cube", "sphere", "cylinder"]


Size = Annotated[float, Field(gt=0.01, le=0.12)]
Mass = Annotated[float, Field(gt=0.0, le=2.0)]
Friction = Annotated[float, Field(ge=0.0, le=5.0)]


class ObjectRanges(_Frozen):
    """Where each property of the object is drawn from (uniformly)."""

    shapes: tuple[Shape, ...] = Field(("cube",), min_length=1)
    size: tuple[Size, Size] = Field((0.04, 0.06), description="edge or diameter (m)")
    mass: tuple[Mass, Mass] = Field((0.05, 0.25), description="kg")
    friction: tuple[Friction, Friction] = Field((0.6, 1.0), description="Coulomb coefficient")
    region: Region = Region()
    colour: tuple[Unit, Unit, Unit, Unit] = (0.85, 0.1, 0.1, 1.0)

    @model_validator(mode="after")
    def _ordered(self) -> ObjectRanges:
        for name in ("size", "mass", "friction"):
            low, high = getattr(self, name)
            if low > high:
                raise ValueError(f"the {name} range is [low, high], not [{low:g}, {high:g}]")
        return self


class SceneRanges(_Frozen):
    """A fixed table and viewer, and the ranges the object is drawn from."""

    table: Table = Table()
    viewer: tuple[float, float, float] = Scene().viewer
    object: ObjectRanges = ObjectRanges()

    @model_validator(mode="after")
    def _region_on_table(self) -> SceneRanges:
        region = self.object.region
        if not all(self.table.covers(x, y) for x in region.x for y in region.y):
            raise ValueError("the object's region lies outside the table top")
        return self

    def draw(self, seed: int, clutter: int = 0) -> Scene:
        """The scene of ``seed``: every property of the object drawn within its range, and
        ``clutter`` more objects around it (the first, named ``object``, is acted on).

        >>> ranges = SceneRanges()
        >>> ranges.draw(3) == ranges.draw(3), ranges.draw(3) == ranges.draw(4)
        (True, False)
        >>> low, high = ranges.object.mass
        >>> all(low <= ranges.draw(seed).object.mass <= high for seed in range(20))
        True
        """
        rng = np.random.default_rng(seed)
        spec = self.object
        region = spec.region
        x, y = rng.uniform((region.x[0], region.y[0]), (region.x[1], region.y[1]))
        drawn = SceneObject(
            shape=spec.shapes[int(rng.integers(len(spec.shapes)))],
            size=float(rng.uniform(*spec.size)),
            mass=float(rng.uniform(*spec.mass)),
            friction=float(rng.uniform(*spec.friction)),
            colour=spec.colour,
            region=region,
            position=(float(x), float(y)),
        )
        if not clutter:
            return Scene(table=self.table, object=drawn, viewer=self.viewer)
        named = drawn.model_copy(update={"name": "object"})
        return Scene(table=self.table, objects=_cluttered(named, clutter, seed), viewer=self.viewer)


CLUTTER = ObjectRanges(
    shapes=("cube", "cylinder"),
    size=(0.03, 0.06),
    region=Region(x=(0.2, 0.36), y=(-0.26, 0.06)),
    colour=(0.2, 0.45, 0.85, 1.0),
)
"""What the extra objects of a cluttered scene are drawn from (within reach of the right
arm, around the default region)."""

CLUTTER_GAP = 0.015
"""m at least between the sides of any two objects of a cluttered scene (their bounding
circles), as between two cubes 1.5 cm apart."""

CLUTTER_TRIES = 1000


def _cluttered(target: SceneObject, count: int, seed: int) -> tuple[SceneObject, ...]:
    """``target`` and ``count`` objects drawn from ``CLUTTER`` around it, none closer to
    another than ``CLUTTER_GAP``."""
    rng = np.random.default_rng([seed, 1])
    placed = [target]
    for index in range(count):
        for _ in range(CLUTTER_TRIES):
            size = float(rng.uniform(*CLUTTER.size))
            x, y = rng.uniform(
                (CLUTTER.region.x[0], CLUTTER.region.y[0]),
                (CLUTTER.region.x[1], CLUTTER.region.y[1]),
            )
            candidate = SceneObject(
                name=f"clutter{index + 1}",
                shape=CLUTTER.shapes[int(rng.integers(len(CLUTTER.shapes)))],
                size=size,
                mass=float(rng.uniform(*CLUTTER.mass)),
                friction=float(rng.uniform(*CLUTTER.friction)),
                colour=CLUTTER.colour,
                position=(float(x), float(y)),
            )
            if all(_apart(candidate, other) for other in placed):
                placed.append(candidate)
                break
        else:
            raise ValueError(f"no room on the table for {count} more objects around the object")
    return tuple(placed)


def _apart(one: SceneObject, other: SceneObject) -> bool:
    assert one.position is not None and other.position is not None
    reach = (one.width + other.width) / np.sqrt(2) + CLUTTER_GAP
    return bool(np.hypot(*np.subtract(one.position, other.position)) >= reach)


def load_scene_ranges(path: Path) -> SceneRanges:
    """The scene ranges in a YAML file, read by the strict reader (every problem at its line)."""
    from groundwork.yamlmodel import load_model

    return load_model(path, SceneRanges)
