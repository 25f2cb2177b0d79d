"""Motions: what the action queue runs step by step until done (within tolerance) or timed out.

A motor program is a sequence of motions; each motion sets the body's joint targets on every
physics step and says when it is done. Joint moves follow a path of joint positions with a
minimum-jerk time law whose peak joint speed is bounded, as iCub's Cartesian controller does.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sim import exact
from sim.physics import TIMESTEP

if TYPE_CHECKING:
    from sim.embodiment import Embodiment
    from sim.kinematics import Pose

SETTLE_TIME = 1.5
"""Seconds a joint move may take beyond its planned duration to come within tolerance."""

STILL_SPEED = 0.05
"""rad/s (or m/s for fingers) below which a joint counts as still (STOP's threshold)."""

SETTLED_SPEED = 0.02
"""rad/s below which a move's joints count as settled: stricter than ``STILL_SPEED``, so
that a hold right after a move finds the arm still."""


@dataclass(frozen=True)
class MotionResult:
    """How a motion ended: ``done`` within tolerance, or not, and why."""

    done: bool
    reason: str = ""
    stopped_early: bool = False


class Motion(ABC):
    """One command of a motor program, run by the action queue one physics step at a time."""

    description: str = "motion"

    @property
    @abstractmethod
    def timeout(self) -> float:
        """Seconds after which the queue gives up on this motion."""

    @abstractmethod
    def tick(self, body: Embodiment, elapsed: float) -> MotionResult | None:
        """Set the body's targets for the next step; a result once the motion is over."""

    def timed_out(self, body: Embodiment) -> MotionResult:
        """The result when ``timeout`` passes; motions with a tolerance say how far they are."""
        return MotionResult(False, f"{self.description}: timed out after {self.timeout:.1f} s")


def minimum_jerk(fraction: float) -> float:
    """The minimum-jerk profile: 0 at 0, 1 at 1, zero speed and acceleration at both ends.

    >>> [round(minimum_jerk(f), 3) for f in (0.0, 0.5, 1.0)]
    [0.0, 0.5, 1.0]
    """
    f = min(max(fraction, 0.0), 1.0)
    return f * f * f * (10.0 - 15.0 * f + 6.0 * f * f)


PEAK_SPEED_FACTOR = 1.875
"""Peak over mean speed of the minimum-jerk profile."""


class JointMove(Motion):
    """Drive joints ``joints`` (indices into the body's movable joints) along ``path``.

    ``path`` is an (n, len(joints)) array of positions from the current ones to the goal.
    The time law keeps every joint below ``max_speed`` (rad/s). When ``tool_target`` is given,
    the move is done once the tool frame is within ``tolerance`` of it and the joints are
    still; ``until`` ends the move early (the arm stops where it is), e.g. on contact.
    """

    def __init__(
        self,
        description: str,
        joints: np.ndarray,
        path: np.ndarray,
        max_speed: float,
        tool_target: Pose | None = None,
        tolerance: float = 0.01,
        until: Callable[[], bool] | None = None,
        min_duration: float = 0.3,
    ) -> None:
        self.description = description
        self.joints = joints
        self.max_speed = max_speed
        self.min_duration = min_duration
        self.tool_target = tool_target
        self.tolerance = tolerance
        self.until = until
        self.follow(path)

    def follow(self, path: np.ndarray) -> None:
        """Take ``path`` as the way to go, and time it."""
        self.path = path
        steps = np.abs(np.diff(path, axis=0)).max(axis=1) if len(path) > 1 else np.zeros(0)
        self.arc = np.concatenate([[0.0], np.cumsum(steps)])
        self.duration = max(
            self.min_duration, PEAK_SPEED_FACTOR * float(self.arc[-1]) / self.max_speed
        )

    @property
    def timeout(self) -> float:
        return self.duration + SETTLE_TIME

    def reference(self, elapsed: float) -> np.ndarray:
        """The joint targets ``elapsed`` seconds into the move."""
        if self.arc[-1] == 0.0:
            return self.path[-1]
        s = minimum_jerk(elapsed / self.duration) * self.arc[-1]
        index = int(np.searchsorted(self.arc, s, side="right")) - 1
        if index >= len(self.path) - 1:
            return self.path[-1]
        span = self.arc[index + 1] - self.arc[index]
        weight = 0.0 if span == 0 else (s - self.arc[index]) / span
        return self.path[index] + weight * (self.path[index + 1] - self.path[index])

    def tool_error(self, body: Embodiment) -> float:
        """Distance (m) of the tool frame from the target, 0 when the move has none."""
        if self.tool_target is None:
            return 0.0
        return exact.norm(body.tool_pose()[0] - self.tool_target[0])

    def tick(self, body: Embodiment, elapsed: float) -> MotionResult | None:
        if self.until is not None and self.until():
            body.targets[self.joints] = body.joint_positions()[self.joints]
            return MotionResult(True, "", stopped_early=True)
        body.targets[self.joints] = self.reference(elapsed)
        if elapsed < self.duration:
            return None
        still = np.abs(body.joint_velocities()[self.joints]).max() < SETTLED_SPEED
        if still and self.tool_error(body) <= self.tolerance:
            return MotionResult(True)
        return None

    def timed_out(self, body: Embodiment) -> MotionResult:
        error = self.tool_error(body)
        if error > self.tolerance:
            return MotionResult(
                False,
                f"{self.description}: the hand stopped {error * 100:.1f} cm from its target"
                f" (tolerance {self.tolerance * 100:.1f} cm)",
            )
        return MotionResult(False, f"{self.description}: the joints did not come to rest")


STILL_WINDOW = 0.1
"""s over which a hold measures how fast each joint moves: the change of its measured position
over this window, divided by it. One step's velocity is no measure of motion: a joint held on
its limit, or a finger pressing on the object, shows contact-solver spikes of 0.05-0.4 rad/s
while it moves a fraction of a milliradian in a second."""


class Hold(Motion):
    """Keep the current targets for ``duration`` seconds (iCub's wait state), or until
    ``until`` holds; ``peak_speed`` is the fastest any joint moved meanwhile (rad/s: its
    position's change over any ``STILL_WINDOW``, divided by the window; over the whole hold if
    it is shorter), and ``peak_joint`` which (an index into the body's movable joints)."""

    def __init__(
        self, description: str, duration: float, until: Callable[[], bool] | None = None
    ) -> None:
        self.description = description
        self.duration = duration
        self.until = until
        self.peak_speed = 0.0
        self.peak_joint = 0
        self.speed = 0.0
        """The fastest any joint moves over the latest window (rad/s)."""
        self._positions: deque[tuple[float, np.ndarray]] = deque()

    @property
    def timeout(self) -> float:
        return self.duration + TIMESTEP

    def tick(self, body: Embodiment, elapsed: float) -> MotionResult | None:
        self._measure(elapsed, body.joint_positions())
        if self.until is not None and self.until():
            return MotionResult(True, stopped_early=True)
        return MotionResult(True) if elapsed >= self.duration else None

    def _measure(self, elapsed: float, positions: np.ndarray) -> None:
        window = self._positions
        window.append((elapsed, positions))
        while len(window) > 1 and elapsed - window[1][0] >= STILL_WINDOW - TIMESTEP / 2:
            window.popleft()
        span = elapsed - window[0][0]
        if span <= 0.0:
            return
        speeds = np.abs(positions - window[0][1]) / max(span, STILL_WINDOW)
        fastest = int(speeds.argmax())
        self.speed = float(speeds[fastest])
        if speeds[fastest] > self.peak_speed:
            self.peak_speed, self.peak_joint = float(speeds[fastest]), fastest

    def timed_out(self, body: Embodiment) -> MotionResult:
        # A hold whose condition never came still held for its whole duration.
        return MotionResult(True)


class Instant(Motion):
    """A change of state that takes no time (a face shown, a hand state set)."""

    def __init__(self, description: str, action: Callable[[], None]) -> None:
        self.description = description
        self.action = action

    @property
    def timeout(self) -> float:
        return TIMESTEP

    def tick(self, body: Embodiment, elapsed: float) -> MotionResult | None:
        self.action()
        return MotionResult(True)
