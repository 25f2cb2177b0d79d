"""Probes: observers that edit the world while an episode runs, to test that the outcome checks
see what happened (a check that a probe cannot make fail proves nothing)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sim.embodiment import Embodiment
from sim.episode import ActionRecord
from sim.world import World

PROBE_SPOT = (0.5, 0.6)
"""Where the drop probe puts the object: half-way along the table's length, 0.6 of its
half-width to the left (+y, the idle arm's side, away from the acting hand)."""


class DropProbe:
    """At simulated time ``at``, moves the object out of the hand onto the table (on the idle
    arm's side, at rest): a hand that was holding it holds nothing from then on."""

    def __init__(self, at: float) -> None:
        self.at = at
        self.done = False

    def observe(self, world: World, body: Embodiment) -> None:
        if self.done or world.time < self.at or world.object is None:
            return
        table = world.scene.table
        x = table.near_edge + PROBE_SPOT[0] * table.size[0]
        y = PROBE_SPOT[1] * table.size[1] / 2
        half = float(np.ptp(np.array(world.client.getAABB(world.object))[:, 2])) / 2
        world.client.resetBasePositionAndOrientation(
            world.object, (x, y, table.height + half + 0.001), (0, 0, 0, 1)
        )
        world.client.resetBaseVelocity(world.object, (0, 0, 0), (0, 0, 0))
        self.done = True


def held_span(actions: Sequence[ActionRecord]) -> tuple[float, float] | None:
    """From the end of the first achieved GRASP to the start of the RELEASE after it (or the
    episode's end): when the object must be in the hand; None without an achieved GRASP."""
    for index, action in enumerate(actions):
        if action.name == "grasp" and action.achieved:
            end = next(
                (later.start for later in actions[index + 1 :] if later.name == "release"),
                actions[-1].end,
            )
            return action.end, end
    return None


class MoveNeighbour:
    """At simulated time ``at``, puts the other object ``name`` at ``centre`` (x, y, z), at
    rest, as a hand that knocked it would have; or (``centre`` None) from ``at`` on, at every
    step, on top of the object acted on, as if it had come up with it: the program then
    running must say so."""

    def __init__(
        self, name: str, at: float, centre: tuple[float, float, float] | None = None
    ) -> None:
        self.name = name
        self.at = at
        self.centre = centre
        self.done = False

    def observe(self, world: World, body: Embodiment) -> None:
        if (self.done and self.centre is not None) or world.time < self.at:
            return
        neighbour = world.others[self.name]
        centre = self.centre
        if centre is None:
            assert world.object is not None
            client = world.client
            top = client.getAABB(world.object)[1][2]
            low, high = (np.array(corner) for corner in client.getAABB(neighbour))
            x, y, _ = world.object_position()
            centre = (x, y, top + (high[2] - low[2]) / 2 + 0.001)
        world.client.resetBasePositionAndOrientation(neighbour, centre, (0, 0, 0, 1))
        world.client.resetBaseVelocity(neighbour, (0, 0, 0), (0, 0, 0))
        self.done = True
