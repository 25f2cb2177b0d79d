"""The action queue, in the manner of iCub's actionPrimitives library.

``push_action(name)`` appends a motor program, ``push_wait(seconds)`` a wait state, ``clear()``
drops what has not run. ``run()`` is the step loop: it runs the head of the queue, one physics
step at a time, motion after motion until the program is over (each motion ends when it is
done within tolerance or its timeout passes), records the program's checked outcome, then
takes the next action. From a GRASP to its RELEASE the hold watch (:mod:`sim.hold`) checks
after every step that the object is still in the hand, and judges each outcome knowing it;
every outcome is judged on the other objects of the scene too (:mod:`sim.neighbours`).

While a program works on the object (:data:`sim.gaze.LOOKS_AT_OBJECT`), the gaze runs beside
it, as iCub's gaze controller runs beside its arm controller: at the start of every motion the
head is turned (again) to where the object is, and the turn is finished before the next
program starts.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

from sim.embodiment import Embodiment
from sim.episode import ActionRecord
from sim.errors import UnknownMotorProgramError
from sim.gaze import LOOKS_AT_OBJECT
from sim.hold import HoldWatch
from sim.motion import Hold, Motion, MotionResult
from sim.neighbours import NeighbourWatch
from sim.outcome import Outcome, Program
from sim.programs import MOTOR_PROGRAMS
from sim.world import World

WAIT = "wait"
"""The name a wait state has in the episode."""


class Observer(Protocol):
    """Something that looks at the world before the first step and after every step (a
    camera, a recorder)."""

    def observe(self, world: World, body: Embodiment) -> None:
        """Look at the world as it is now."""


@dataclass(frozen=True)
class _Queued:
    name: str
    wait: float | None = None


class ActionQueue:
    """Actions waiting to run on ``body`` in ``world``; ``observers`` see every step."""

    def __init__(self, world: World, body: Embodiment, observers: Sequence[Observer] = ()) -> None:
        self.world = world
        self.body = body
        self.observers = list(observers)
        self._queue: deque[_Queued] = deque()
        self._look: Motion | None = None
        self._look_started = 0.0
        self.hold = HoldWatch(body)
        self.neighbours = NeighbourWatch(world)

    def __len__(self) -> int:
        return len(self._queue)

    def push_action(self, name: str) -> None:
        """Append motor program ``name``; ``UnknownMotorProgramError`` if there is none."""
        if name not in MOTOR_PROGRAMS:
            raise UnknownMotorProgramError(name, tuple(MOTOR_PROGRAMS))
        self._queue.append(_Queued(name))

    def push_wait(self, seconds: float) -> None:
        """Append a wait state: the robot keeps its posture for ``seconds``."""
        self._queue.append(_Queued(WAIT, seconds))

    def clear(self) -> None:
        """Drop every action that has not run yet."""
        self._queue.clear()

    def run(
        self,
        stop_on_failure: bool = False,
        on_action: Callable[[ActionRecord], None] | None = None,
    ) -> list[ActionRecord]:
        """Run the queue until it is empty; one record per action, in order, each also given
        to ``on_action`` as soon as the action is over.

        With ``stop_on_failure`` the first failed outcome clears the queue: the actions that
        did not run are recorded with ``ran`` false and the reason.
        """
        records: list[ActionRecord] = []
        self._observe()
        while self._queue:
            item = self._queue.popleft()
            start = self.world.time
            program = (
                _wait(item.wait) if item.wait is not None else MOTOR_PROGRAMS[item.name](self.body)
            )
            self.hold.begin(item.name)
            self.neighbours.begin()
            outcome = self.hold.judge(self._drive(program, looks=item.name in LOOKS_AT_OBJECT))
            outcome = self.neighbours.judge(item.name, outcome)
            done = [
                ActionRecord(
                    item.name,
                    start,
                    self.world.time,
                    outcome.achieved,
                    outcome.reason,
                    measured={key: float(value) for key, value in outcome.measured.items()},
                )
            ]
            if stop_on_failure and not outcome.achieved:
                skipped = [queued.name for queued in self._queue]
                self.clear()
                now = self.world.time
                done.extend(
                    ActionRecord(name, now, now, False, f"not run: {item.name} failed", ran=False)
                    for name in skipped
                )
            for record in done:
                records.append(record)
                if on_action is not None:
                    on_action(record)
        return records

    def _drive(self, program: Program, looks: bool) -> Outcome:
        """Run one program's motions on the physics, step by step, to its outcome; with
        ``looks``, the head keeps turning to the object meanwhile."""
        try:
            motion = next(program)
            while True:
                if looks:
                    self._look_at_object()
                result = self._run_motion(motion)
                motion = program.send(result)
        except StopIteration as finished:
            outcome: Outcome = finished.value
        while self._look is not None:  # the head comes to rest before the next program
            self._step()
        return outcome

    def _look_at_object(self) -> None:
        if self.world.object is None:
            return
        moves = self.body.gaze.look_at(self.world.object_position(), "look at the object")
        self._look = moves[0] if moves else None
        self._look_started = self.world.time

    def _run_motion(self, motion: Motion) -> MotionResult:
        started = self.world.time
        while True:
            elapsed = self.world.time - started
            result = motion.tick(self.body, elapsed)
            if result is not None:
                return result
            if elapsed >= motion.timeout:
                return motion.timed_out(self.body)
            self._step()

    def _step(self) -> None:
        """One physics step, with the gaze's own motion (if any) beside the program's."""
        if self._look is not None:
            elapsed = self.world.time - self._look_started
            if self._look.tick(self.body, elapsed) is not None or elapsed >= self._look.timeout:
                self._look = None
        self.body.apply()
        self.world.step()
        self.hold.check()
        self._observe()

    def _observe(self) -> None:
        for observer in self.observers:
            observer.observe(self.world, self.body)


def _wait(seconds: float) -> Program:
    yield Hold("wait", seconds)
    return Outcome(True, f"waited {seconds:g} s")
