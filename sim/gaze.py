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

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from sim.motion import JointMove

if TYPE_CHECKING:
    from sim.embodiment import Embodiment

NECK_SPEED = 1.0
"""rad/s: the peak speed of the neck joints while the head turns."""

LOOK_TIME = 0.3
"""s: the shortest head turn."""

LOOK_TOLERANCE = 0.002
"""rad: the solver stops once the face points this close to the fixation point."""

LOOKS_AT_OBJECT = frozenset({"push", "pull", "grasp", "release"})
"""Motor programs during which the head looks at the object (the hand works on it)."""


def _angles(direction: np.ndarray) -> np.ndarray:
    """Yaw and pitch (rad) of ``direction`` (in the face frame; x out of the face)."""
    x, y, z = direction
    return np.array([np.arctan2(y, x), np.arctan2(z, np.hypot(x, y))])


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
        local = rotation.T @ (np.asarray(point, dtype=float) - position)
        return local / np.linalg.norm(local)

    def error(self, point: Sequence[float]) -> float:
        """The angle (rad) between where the face points now and ``point``."""
        return float(np.arccos(np.clip(self.direction(point)[0], -1.0, 1.0)))

    def solve(self, point: Sequence[float], joints: np.ndarray) -> tuple[np.ndarray, float]:
        """Positions of ``joints`` that turn the face to ``point``, from the commanded posture
        and within the joints' limits, and how far off (rad) the face then still points."""
        q = self.body.targets.copy()
        lower = self.body.kinematics.lower[joints]
        upper = self.body.kinematics.upper[joints]
        for _ in range(8):
            residual = _angles(self.direction(point, q))
            if np.abs(residual).max() < LOOK_TOLERANCE:
                break
            jacobian = np.zeros((2, len(joints)))
            for column, joint in enumerate(joints):
                nudged = q.copy()
                nudged[joint] += 1e-4
                jacobian[:, column] = (_angles(self.direction(point, nudged)) - residual) / 1e-4
            step = np.linalg.lstsq(jacobian, -residual, rcond=None)[0]
            q[joints] = np.clip(q[joints] + step, lower, upper)
        off = float(np.arccos(np.clip(self.direction(point, q)[0], -1.0, 1.0)))
        return q[joints], off

    def look_at(
        self, point: Sequence[float], description: str, trunk: bool = False
    ) -> list[JointMove]:
        """The move that turns the head to ``point``: the neck's, or with ``trunk`` the neck's
        and the trunk's if the neck alone falls short (none for a robot without a neck)."""
        if len(self.neck) == 0:
            return []
        joints = self.neck
        goal, off = self.solve(point, joints)
        if trunk and off > LOOK_TOLERANCE * 5 and len(self.trunk):
            joints = np.concatenate([self.trunk, self.neck])
            goal, _ = self.solve(point, joints)
        path = np.array([self.body.targets[joints], goal])
        return [JointMove(description, joints, path, NECK_SPEED, min_duration=LOOK_TIME)]
