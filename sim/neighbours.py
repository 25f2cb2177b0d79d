"""The other objects of the scene: every program is judged on what it did to them too.

A program acts on one object (the target); the others must stay where they were. Compared
with where each was when the program began, a neighbour that was lifted with the target, that
ended on the floor, was knocked over or moved more than ``DISTURBED`` fails the program, whose
reason then says what happened to which object (``grasp: lifted 'blue' with 'red'``,
``push: the neighbour 'red' was knocked onto the floor``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from sim import exact
from sim.outcome import Outcome
from sim.world import World

DISTURBED = 0.01
"""m a neighbour may move (its centre) during one program: a finger brushing it nudges it a
millimetre or two."""

LIFTED = 0.02
"""m a neighbour's lowest point must rise to count as lifted (with the target)."""

TIPPED = np.radians(30.0)
"""rad a neighbour may tilt from how it stood before it counts as knocked over."""


@dataclass(frozen=True)
class Where:
    """A neighbour's centre, lowest point and orientation at one instant."""

    centre: np.ndarray
    bottom: float
    orientation: tuple[float, ...]


class NeighbourWatch:
    """Remembers where the other objects of ``world`` were when a program began, and judges
    its outcome on what became of them."""

    def __init__(self, world: World) -> None:
        self.world = world
        self._before: dict[str, Where] = {}

    def begin(self) -> None:
        """A program starts: remember where every neighbour is."""
        self._before = {name: self._where(body) for name, body in self.world.others.items()}

    def judge(self, program: str, outcome: Outcome) -> Outcome:
        """``outcome`` of ``program``, failed with what happened to each neighbour disturbed."""
        happened = [
            what
            for name, body in self.world.others.items()
            if name in self._before
            and (what := self._disturbed(name, self._before[name], self._where(body)))
        ]
        if not happened:
            return outcome
        said = "; ".join(happened)
        if outcome.achieved:
            return replace(outcome, achieved=False, reason=f"{program}: {said} ({outcome.reason})")
        return replace(outcome, reason=f"{outcome.reason}; and {said}")

    def _where(self, body: int) -> Where:
        client = self.world.client
        centre, orientation = client.getBasePositionAndOrientation(body)
        return Where(np.array(centre), float(client.getAABB(body)[0][2]), orientation)

    def _disturbed(self, name: str, before: Where, now: Where) -> str | None:
        """What happened to the neighbour ``name`` between ``before`` and ``now`` (None:
        nothing that counts)."""
        table = self.world.scene.table
        x, y, _ = now.centre
        on_floor = not table.covers(x, y) or now.bottom < table.height / 2
        was_on_floor = before.bottom < table.height / 2
        if on_floor and not was_on_floor:
            return f"the neighbour {name!r} was knocked onto the floor"
        if now.bottom - before.bottom > LIFTED:
            rose = _cm(now.bottom - before.bottom)
            return f"lifted {self.world.target_name!r} with {name!r} ({name!r} rose {rose})"
        if _tilt(self.world, before.orientation, now.orientation) > TIPPED:
            return f"the neighbour {name!r} was knocked over"
        moved = exact.norm(now.centre - before.centre)
        if moved > DISTURBED:
            fell = before.centre[2] - now.centre[2]
            how = f"fell {_cm(fell)}" if fell > DISTURBED else f"was pushed {_cm(moved)}"
            return f"the neighbour {name!r} {how} (at most {_cm(DISTURBED)} counts as staying put)"
        return None


def _cm(metres: float) -> str:
    return f"{metres * 100:.1f} cm"


def _tilt(world: World, before: tuple[float, ...], now: tuple[float, ...]) -> float:
    """The angle (rad) between the neighbour's up axis before and now."""
    client = world.client
    up = [np.array(client.getMatrixFromQuaternion(q)).reshape(3, 3)[:, 2] for q in (before, now)]
    return math.acos(min(1.0, max(-1.0, exact.dot(up[0], up[1]))))
