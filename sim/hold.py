"""The hold invariant: from the GRASP that takes the object to the RELEASE that lets it go, the
object stays in the hand, checked after every physics step.

Held means, at every step: the hand holds it (thumb and a finger pressing on opposing sides,
:meth:`~sim.embodiment.Embodiment.holding`), it has not moved more than ``SLIP_TOLERANCE`` in
the palm's frame since the program running began, and, unless that program sets it down (a
held PUSH or PULL slides it along the table), it touches neither the table nor the floor when
it did not at the program's start. A condition that fails for ``LOSS_TIME`` on end (not one
step's contact flicker) is a loss, dated at its first step: the program then running fails
with what happened (``the object fell from the hand onto the table at t = 3.21 s during
STOP``), and every later program until the next GRASP or the RELEASE is judged knowing it
(it fails too, saying that the object it needed in the hand was lost, and when).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from sim import exact
from sim.embodiment import Embodiment
from sim.outcome import Outcome
from sim.physics import TIMESTEP

SLIP_TOLERANCE = 0.015
"""m the object may move in the palm's frame during one program before it counts as slipped
(a held cube settles a few millimetres in the grip as the arm moves)."""

LOSS_TIME = 0.025
"""s a condition of the hold must fail on end to be a loss: contacts flicker for a step or two
while the solver settles a grip."""

LOW = 0.01
"""m above the table top under which the object's lowest point may touch it (contacts are
only asked for then)."""

SETS_DOWN = frozenset({"push", "pull"})
"""Programs that, holding the object, set it down on the table and slide it (in the hand)."""

TAKES_HOLD = "grasp"
LETS_GO = "release"


@dataclass(frozen=True)
class Loss:
    """How and when the object left the hand: ``what`` happened at ``time`` during ``program``
    (the index ``action`` in the plan)."""

    what: str
    time: float
    program: str
    action: int

    @property
    def reason(self) -> str:
        return f"the object {self.what} at t = {self.time:.2f} s during {self.program.upper()}"


class HoldWatch:
    """Watches ``body``'s hold on the world's object between a GRASP and its RELEASE."""

    def __init__(self, body: Embodiment) -> None:
        self.body = body
        self.world = body.world
        self.armed = False
        self.loss: Loss | None = None
        self._program = ""
        self._action = -1
        self._reference: np.ndarray | None = None
        self._grounded = False
        self._pending: tuple[float, str] | None = None

    def begin(self, program: str) -> None:
        """Program ``program`` starts: GRASP takes hold anew, RELEASE lets go; any other
        program of the span is watched from where it finds the object."""
        self._action += 1
        self._program = program
        self._pending = None
        if program in (TAKES_HOLD, LETS_GO):
            self.armed = False
            if program == TAKES_HOLD:
                self.loss = None
            return
        if self.armed:
            self._reference = self._in_palm()
            self._grounded = self._touching_ground()

    def check(self) -> None:
        """After a physics step: a loss if a condition of the hold has failed for LOSS_TIME."""
        if not self.armed:
            return
        problem = self._problem()
        if problem is None:
            self._pending = None
            return
        if self._pending is None:
            self._pending = (self.world.time, problem)
        if self.world.time - self._pending[0] >= LOSS_TIME - TIMESTEP / 2:
            # Dated at its first step, said as it is once confirmed (a dropped object has
            # reached the table by then).
            self.loss = Loss(problem, self._pending[0], self._program, self._action)
            self.armed = False

    def judge(self, outcome: Outcome) -> Outcome:
        """The outcome of the program that just ended, judged knowing the hold."""
        if self._program == TAKES_HOLD:
            self.armed = outcome.achieved and self.body.holding()
            return outcome
        loss = self.loss
        if self._program == LETS_GO:
            self.loss = None
        if loss is None:
            return outcome
        if loss.action == self._action:
            own = "" if outcome.achieved else f" ({outcome.reason})"
            return replace(outcome, achieved=False, reason=f"{self._program}: {loss.reason}{own}")
        return replace(
            outcome,
            achieved=False,
            reason=f"{outcome.reason}; but it ran without the object in the hand: {loss.reason}",
        )

    # The conditions.

    def _problem(self) -> str | None:
        """What is wrong with the hold now, in words (None: the object is held)."""
        if not self.body.holding():
            ground = self._ground_touched()
            if ground == "floor":
                return "fell from the hand to the floor"
            if self._program in SETS_DOWN:
                return "was pushed out of the hand"
            if ground == "table":
                return "fell from the hand onto the table"
            if self.body.touching():
                return "slipped out of the grip (thumb and fingers no longer on opposing sides)"
            return "fell from the hand"
        assert self._reference is not None
        slip = exact.norm(self._in_palm() - self._reference)
        if slip > SLIP_TOLERANCE:
            return f"slipped {slip * 100:.1f} cm in the hand (at most {SLIP_TOLERANCE * 100:.1f})"
        if not self._grounded and self._program not in SETS_DOWN and self._low():
            ground = self._ground_touched()
            if ground is not None:
                return f"sank onto the {ground} in the hand"
        return None

    def _in_palm(self) -> np.ndarray:
        """The object's centre in the frame of the hand's first link (the palm)."""
        assert self.world.object is not None
        client = self.body.client
        state = client.getLinkState(self.body.body, self.body.hand_links()[0])
        inverse = client.invertTransform(state[4], state[5])
        centre = client.getBasePositionAndOrientation(self.world.object)[0]
        return np.array(client.multiplyTransforms(*inverse, centre, (0, 0, 0, 1))[0])

    def _low(self) -> bool:
        """Whether the object's lowest point is near the table top's height or below it (where
        it may touch the table or the floor): the cheap test before asking for contacts."""
        bottom = self.body.client.getAABB(self.world.object)[0][2]
        return bool(bottom < self.world.scene.table.height + LOW)

    def _ground_touched(self) -> str | None:
        """``floor`` or ``table`` if the object touches it now, else None."""
        client = self.body.client
        if client.getContactPoints(self.world.object, self.world.floor):
            return "floor"
        if client.getContactPoints(self.world.object, self.world.table):
            return "table"
        return None

    def _touching_ground(self) -> bool:
        return self._ground_touched() is not None
