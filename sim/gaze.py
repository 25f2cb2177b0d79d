"""Gaze: the head turns so that the face looks at a point, in the manner of iCub's gaze
controller (``iKinGazeCtrl``), reduced to the neck.

iCub's gaze controller takes a fixation point in space and moves neck (and eyes) along
minimum-jerk trajectories until the head points at it. Here the fixation point is turned into
neck angles on the robot's kinematic twin (a few Newton steps on pitch and yaw, the roll held
level), and the neck follows a :class:`~sim.motion.JointMove` to them. The head looks at the
person in front of the table (the scene's ``viewer``) while the face shows an expression, and
at the object while the hand works on it (the action queue starts that look in parallel with
the arm, as the controller runs beside the arm's own controller on the robot).

A robot without neck joints (the Panda, whose face is a panel on its base) has a gaze that
cannot move: looking is then a no-op and :meth:`Gaze.error` says how far off it is.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from sim import exact
from sim.motion import JointMove

if TYPE_CHECKING:
    from sim.embodiment import Embodiment

NECK_SPEED = 1.0
"""rad/s: the peak speed of the neck joints while the head turns."""

LOOK_TIME = 0.3
"""s: the shortest head turn."""

SOLVER_STEPS = 20
"""Newton steps of the gaze solver at most."""

MAX_STEP = 0.25
"""rad: the largest change of a joint in one of the solver's steps."""

LOOK_TOLERANCE = 0.002
"""rad: the solver stops once the face points this close to the fixation point."""

HAND_KEPT = 0.02
"""m: turning the face with the trunk while holding, the hand stays this close to where it was
and no more than ``HAND_SAG`` lower (the arm makes up for the trunk), or the turn is refused
before it runs. Leant back to its limit for a viewer 1.9 m high, the arm keeps the hand within
1.5 cm; left to go with the trunk, the hand set the held cube down on the table."""

HAND_SAG = 0.005
"""m the hand may end lower than it was while the trunk turns the face."""

TURN_WAYPOINTS = 8
"""Waypoints of a trunk turn along which the arm's make-up posture is solved."""

LOOKS_AT_OBJECT = frozenset({"push", "pull", "grasp", "release"})
"""Motor programs during which the head looks at the object (the hand works on it)."""


def _angles(direction: np.ndarray) -> np.ndarray:
    """How far ``direction`` (a unit vector in the face frame; x out of the face) is from
    straight ahead, to the side and up: the angle between them (rad) along the unit vector of
    its (y, z). Unlike yaw and pitch angles, smooth up to a point straight behind the face: a
    viewer high above a face turned down to the object has a yaw of nearly pi, and the
    solver's steps from it swung the neck from limit to limit."""
    _, y, z = direction
    side = math.hypot(y, z)
    if side < 1e-12:
        return np.zeros(2)
    angle = math.atan2(side, direction[0])
    return angle * np.array([y, z]) / side


def _off(direction: np.ndarray) -> float:
    """The angle (rad) between ``direction`` (a unit vector in the face frame) and straight
    ahead."""
    return math.acos(min(1.0, max(-1.0, float(direction[0]))))


class Gaze:
    """Turns ``body``'s head with the neck joints ``neck``; when the neck alone cannot turn the
    face to the point (its limits reached, the trunk bent over the table), the ``trunk``
    joints straighten up as well (the hand, and what it holds, going with them)."""

    def __init__(self, body: Embodiment, neck: Sequence[str], trunk: Sequence[str] = ()) -> None:
        self.body = body
        self.neck = np.array([body.index[name] for name in neck], dtype=int)
        self.trunk = np.array([body.index[name] for name in trunk], dtype=int)

    def direction(self, point: Sequence[float], positions: np.ndarray | None = None) -> np.ndarray:
        """Where ``point`` lies in the face frame (unit vector; x out of the face), with the
        joints at ``positions`` (on the twin) or as measured now (None)."""
        face = self.body.face
        if positions is None:
            position, orientation = face.place()
        else:
            link = self.body.kinematics.link_pose(positions, face.link)
            position, orientation = self.body.client.multiplyTransforms(*link, *face.offset)
            position = np.array(position)
        rotation = np.array(self.body.client.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        local = exact.matmul(rotation.T, np.asarray(point, dtype=float) - position)
        return local / exact.norm(local)

    def error(self, point: Sequence[float]) -> float:
        """The angle (rad) between where the face points now and ``point``."""
        return _off(self.direction(point))

    def solve(
        self, point: Sequence[float], joints: np.ndarray, start: np.ndarray | None = None
    ) -> tuple[np.ndarray, float]:
        """Positions of ``joints`` that turn the face to ``point``, from the commanded posture
        (or ``start``, a whole posture) and within the joints' limits, and how far off (rad)
        the face then still points."""
        q = (self.body.targets if start is None else start).copy()
        lower = self.body.kinematics.lower[joints]
        upper = self.body.kinematics.upper[joints]
        for _ in range(SOLVER_STEPS):
            residual = _angles(self.direction(point, q))
            if np.abs(residual).max() < LOOK_TOLERANCE:
                break
            jacobian = np.zeros((2, len(joints)))
            for column, joint in enumerate(joints):
                nudged = q.copy()
                nudged[joint] += 1e-4
                jacobian[:, column] = (_angles(self.direction(point, nudged)) - residual) / 1e-4
            step = exact.least_squares(jacobian, -residual)
            # A full Newton step from a head turned far aside overshoots (the trunk was sent
            # to its forward limit for a viewer it should have leant back for).
            step *= min(1.0, MAX_STEP / max(float(np.abs(step).max()), 1e-12))
            q[joints] = np.clip(q[joints] + step, lower, upper)
        off = _off(self.direction(point, q))
        return q[joints], off

    def look_at(self, point: Sequence[float], description: str) -> list[JointMove]:
        """The move that turns the head to ``point`` with the neck (none for a robot without
        a neck)."""
        if len(self.neck) == 0:
            return []
        goal, _ = self.solve(point, self.neck)
        path = np.array([self.body.targets[self.neck], goal])
        return [JointMove(description, self.neck, path, NECK_SPEED, min_duration=LOOK_TIME)]

    def face(
        self, point: Sequence[float], description: str, hold_hand: bool
    ) -> tuple[list[JointMove], float]:
        """The move that turns the face to ``point`` (a viewer) and how far off (rad) it will
        then point: the neck, and the trunk too if the neck alone falls short. With
        ``hold_hand`` (the hand holds the object) the arm makes up for the trunk, the hand
        staying where it is; ``Unreachable`` if it cannot (nothing has moved then)."""
        if len(self.neck) == 0:
            return [], self.error(point)
        joints = self.neck
        goal, off = self.solve(point, joints)
        if off > LOOK_TOLERANCE * 5 and len(self.trunk):
            # From where the neck alone turned it: from a head turned down and aside to the
            # object, the trunk was sent bending forward for a viewer it should lean back for.
            start = self.body.targets.copy()
            start[joints] = goal
            joints = np.concatenate([self.trunk, self.neck])
            goal, off = self.solve(point, joints, start)
        path = np.array([self.body.targets[joints], goal])
        if hold_hand and len(joints) > len(self.neck):
            joints, path = self._hand_kept(joints, goal)
        return [JointMove(description, joints, path, NECK_SPEED, min_duration=LOOK_TIME)], off

    def check_clear(self, moves: Sequence[JointMove]) -> None:
        """Refuse (``Unreachable``) a turn that would end with an arm (the idle one too) on
        the table or the object (a trunk turn carries both arms); nothing has moved then."""
        from sim.embodiment import Unreachable

        body = self.body
        body.kinematics.follow(body.world)  # the twin's objects where the real ones are now
        q = body.targets.copy()
        for move in moves:
            q[move.joints] = move.path[-1]
        blocked = body.blocked(q) if any(len(m.joints) > len(self.neck) for m in moves) else ""
        if blocked:
            raise Unreachable(f"turning the trunk to face the viewer, {blocked}")

    def _hand_kept(self, joints: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The trunk and neck's turn to ``goal`` (for ``joints``) with the arm's joints
        solved along it to keep the hand where it is: the joints moved and their path."""
        from sim.embodiment import Unreachable

        body = self.body
        kinematics = body.kinematics
        arm = np.array([joint for joint in body.arm if joint not in joints], dtype=int)
        moved = np.concatenate([joints, arm])
        hand = kinematics.tool_pose(body.targets)
        q = body.targets.copy()
        path = [q[moved]]
        for k in range(1, TURN_WAYPOINTS + 1):
            q[joints] = body.targets[joints] + (goal - body.targets[joints]) * k / TURN_WAYPOINTS
            with kinematics.keeping([int(joint) for joint in joints]):
                solution = kinematics.solve(hand, q, position_tolerance=HAND_SAG / 2)
            q[arm] = solution.positions[arm]
            offset = kinematics.tool_pose(q)[0] - hand[0]
            error = exact.norm(offset)
            if error > HAND_KEPT or offset[2] < -HAND_SAG:
                raise Unreachable(
                    f"turning the trunk to face the viewer, the arm cannot keep the held object"
                    f" where it is (it would move {error * 100:.1f} cm)"
                )
            path.append(q[moved].copy())
        return moved, np.array(path)
