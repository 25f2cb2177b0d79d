"""What a motor program is and what it returns: a generator of motions, and an outcome
measured on the world; and the checks every object outcome shares (the object at rest, lying
on the table top)."""

from __future__ import annotations

from collections.abc import Generator, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from sim import exact
from sim.motion import Hold, Motion, MotionResult
from sim.world import ON_TABLE_GAP

if TYPE_CHECKING:
    from sim.embodiment import Embodiment
    from sim.world import World


@dataclass(frozen=True)
class Outcome:
    """Whether a program achieved its physical outcome, why (or why not), what was measured."""

    achieved: bool
    reason: str
    measured: Mapping[str, float] = field(default_factory=dict)


Program = Generator[Motion, MotionResult, Outcome]
"""A running motor program: yields motions, receives their results, returns the outcome."""


def perform(moves: list[Motion]) -> Generator[Motion, MotionResult, str | None]:
    """Run ``moves`` in turn; the reason of the first that fails, or None."""
    for move in moves:
        result = yield move
        if not result.done:
            return result.reason
    return None


REST_TIMEOUT = 3.0
"""s at most an object outcome waits for the object to come to rest before judging it."""

REST_SPEED = 0.01
"""m/s (and rad/s for its spin) below which the object counts as at rest."""

REST_SPAN = 0.25
"""s the object must stay below ``REST_SPEED`` to count as at rest (a rolling sphere slows
through zero speed only when it stops)."""

PRESSED_IN = 0.01
"""m an object pressed down by the hand may sink into the table's top in the simulation (the
contact's penetration); lower than that, it is under the table or on the floor."""


class Settling(Hold):
    """Wait until the object has been at rest for ``REST_SPAN``, at most ``REST_TIMEOUT``."""

    def __init__(self, world: World) -> None:
        super().__init__("let the object come to rest", REST_TIMEOUT)
        self.world = world
        self.rest_since: float | None = None
        self.elapsed = 0.0

    def tick(self, body: Embodiment, elapsed: float) -> MotionResult | None:
        self.elapsed = elapsed
        if object_speed(self.world) >= REST_SPEED:
            self.rest_since = None
        elif self.rest_since is None:
            self.rest_since = elapsed
        if self.rest_since is not None and elapsed - self.rest_since >= REST_SPAN:
            return MotionResult(True, stopped_early=True)
        return super().tick(body, elapsed)


def object_speed(world: World) -> float:
    """The larger of the object's linear (m/s) and angular (rad/s, times its half-size) speeds."""
    assert world.object is not None and world.target is not None
    linear, angular = world.client.getBaseVelocity(world.object)
    half = max(world.target.extents) / 2
    return max(exact.norm(linear), exact.norm(angular) * half)


def settle(world: World) -> Generator[Motion, MotionResult, str | None]:
    """Wait for the object to come to rest; why not (what was measured) if it did not."""
    yield Settling(world)
    speed = object_speed(world)
    if speed >= REST_SPEED:
        return (
            f"the object was still moving at {speed:.3f} m/s after {REST_TIMEOUT:g} s"
            f" (at rest is below {REST_SPEED:g} m/s)"
        )
    return None


def table_check(world: World) -> str | None:
    """Why the object is not lying on the table top (above its surface, within its extent, not
    on the floor), with what was measured; None when it is, or when it lies on the surface it
    started on (the box it was stacked on)."""
    assert world.object is not None
    table = world.scene.table
    x, y, _ = world.object_position()
    bottom = world.client.getAABB(world.object)[0][2]
    gap = bottom - table.height
    if not table.covers(x, y):
        where = "on the floor" if bottom < table.height / 2 else "off the table top"
        return (
            f"the object is {where}: its centre at ({x:.2f}, {y:.2f}) is outside the table top"
            f" (x {table.near_edge:.2f} to {table.near_edge + table.size[0]:.2f},"
            f" |y| up to {table.size[1] / 2:.2f})"
        )
    if gap < -PRESSED_IN:
        return (
            f"the object's lowest point is {-gap * 100:.1f} cm below the table top"
            f" (on the floor or under the table)"
        )
    if gap > ON_TABLE_GAP and not -PRESSED_IN <= bottom - world.support <= ON_TABLE_GAP:
        return (
            f"the object's lowest point is {gap * 100:.1f} cm above the table top"
            f" (lying on it is within {ON_TABLE_GAP * 100:.1f} cm)"
        )
    return None


def fallen(world: World) -> str | None:
    """Why the object is beyond the table's top (on the floor, under the table, off its
    edge), as :func:`table_check` says it; None when it is on or above the top. A program that
    would act on it says so, rather than that it is out of the arm's reach."""
    assert world.object is not None
    x, y, _ = world.object_position()
    bottom = world.client.getAABB(world.object)[0][2]
    table = world.scene.table
    if table.covers(x, y) and bottom - table.height >= -PRESSED_IN:
        return None
    return table_check(world)
