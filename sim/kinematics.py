"""Inverse kinematics on a kinematic twin: a copy of the robot in its own PyBullet client.

PyBullet's solver (damped least squares) is run repeatedly, each time from the twin's last
answer, until the tool frame is within tolerance; moving the twin never disturbs the
simulated robot, whose joints are only ever driven by its motors.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from groundwork.native import native_output_silenced
from sim import exact
from sim.physics import connect
from sim.world import World, build_object, build_table

STALL = 3
"""Rounds without progress after which the solver gives up on a target."""

Pose = tuple[np.ndarray, np.ndarray]
"""A position (x, y, z) and an orientation quaternion (x, y, z, w), in the world frame."""


@dataclass(frozen=True)
class Solution:
    """Joint positions (one per movable joint) and how far the tool frame ends from its target."""

    positions: np.ndarray
    position_error: float
    orientation_error: float

    def within(self, position_tolerance: float, orientation_tolerance: float) -> bool:
        """Whether both errors are within the given tolerances (m, rad)."""
        return (
            self.position_error <= position_tolerance
            and self.orientation_error <= orientation_tolerance
        )


def orientation_distance(a: Sequence[float], b: Sequence[float]) -> float:
    """The angle (rad) of the rotation between two unit quaternions.

    >>> round(orientation_distance((0, 0, 0, 1), (0, 0, 0.7071068, 0.7071068)), 4)
    1.5708
    """
    return 2.0 * math.acos(min(1.0, abs(exact.dot(a, b))))


KEPT = 1e3
"""The solver's weight of a joint :meth:`Kinematics.keeping` keeps nearly still."""


class Kinematics:
    """The twin of a robot: the same URDF, loaded with the same flags, never stepped.

    ``tool`` is the tool frame as an offset (position, quaternion) in the frame of link
    ``link``; ``damping`` weighs each movable joint in the solver (a large value keeps a joint
    nearly still). ``lean``, if given, is a second weighing for targets the first cannot reach
    (iCub's torso turning and bending over as well): :meth:`leaning` solves with it.
    """

    def __init__(
        self,
        urdf: str,
        base: Pose,
        flags: int,
        link: int,
        tool: Pose,
        damping: Sequence[float],
        lean: Sequence[float] | None = None,
    ) -> None:
        self.client: Any = connect()
        with native_output_silenced():
            self.body = self.client.loadURDF(urdf, base[0], base[1], useFixedBase=True, flags=flags)
        self.link = link
        self.tool = (np.asarray(tool[0], dtype=float), np.asarray(tool[1], dtype=float))
        self.movable = [
            j
            for j in range(self.client.getNumJoints(self.body))
            if self.client.getJointInfo(self.body, j)[2] != self.client.JOINT_FIXED
        ]
        infos = [self.client.getJointInfo(self.body, j) for j in self.movable]
        self.lower = np.array([info[8] for info in infos])
        self.upper = np.array([info[9] for info in infos])
        self.damping = list(damping)
        self.lean = list(lean) if lean is not None else None
        self._weights = self.damping
        self.obstacles: dict[str, int] = {}
        self._copies: dict[str, int] = {}
        assert len(self.damping) == len(self.movable), "one damping value per movable joint"
        assert self.lean is None or len(self.lean) == len(self.movable)

    @contextmanager
    def leaning(self, lean: bool = True) -> Iterator[None]:
        """Solve with the ``lean`` weighing within the block if ``lean`` (the usual one without
        it, or without ``lean``)."""
        self._weights = self.lean if lean and self.lean is not None else self.damping
        try:
            yield
        finally:
            self._weights = self.damping

    @contextmanager
    def keeping(self, joints: Sequence[int]) -> Iterator[None]:
        """Solve with ``joints`` (indices into the movable joints) weighed to stay nearly
        still within the block (another body part moves them: the gaze's trunk)."""
        previous = self._weights
        weights = list(previous)
        for joint in joints:
            weights[joint] = KEPT
        self._weights = weights
        try:
            yield
        finally:
            self._weights = previous

    def close(self) -> None:
        """Disconnect the twin's client."""
        self.client.disconnect()

    def add_obstacles(self, world: World) -> None:
        """Copy the world's table (and its objects) into the twin, for ``contacts``."""
        self.obstacles["table"] = build_table(self.client, world.scene)
        self.set_objects(world)

    def set_objects(self, world: World) -> None:
        """Make the twin's objects those of ``world``: the one acted on is the obstacle
        ``object``, each other one ``neighbour 'NAME'``."""
        for name in [name for name in self.obstacles if name != "table"]:
            self.client.removeBody(self.obstacles.pop(name))
        self._copies = {}
        for name, body in world.bodies.items():
            spec = world.scene.named(name)
            assert spec is not None
            obstacle = "object" if body == world.object else f"neighbour {name!r}"
            self.obstacles[obstacle] = build_object(self.client, spec, (0.0, 0.0, 0.0))
            self._copies[obstacle] = body

    def follow(self, world: World) -> None:
        """Put the twin's objects where the real ones are now."""
        for obstacle, body in self._copies.items():
            pose = world.client.getBasePositionAndOrientation(body)
            self.client.resetBasePositionAndOrientation(self.obstacles[obstacle], *pose)

    def contacts(
        self, positions: np.ndarray, links: Sequence[int], margin: float
    ) -> set[tuple[int, str]]:
        """(link, obstacle) pairs closer than ``margin`` (m) with the joints at ``positions``,
        for the given links of the robot."""
        self._set(positions)
        wanted = set(links)
        found = set()
        for name, obstacle in self.obstacles.items():
            for point in self.client.getClosestPoints(self.body, obstacle, margin):
                if point[3] in wanted:
                    found.add((point[3], name))
        return found

    def _set(self, positions: np.ndarray) -> None:
        self.client.resetJointStatesMultiDof(
            self.body, self.movable, [[float(value)] for value in positions]
        )

    def tool_pose(self, positions: np.ndarray) -> Pose:
        """Where the tool frame is when the joints are at ``positions``."""
        self._set(positions)
        state = self.client.getLinkState(self.body, self.link, computeForwardKinematics=True)
        position, orientation = self.client.multiplyTransforms(
            state[4], state[5], self.tool[0], self.tool[1]
        )
        return np.array(position), np.array(orientation)

    def link_pose(self, positions: np.ndarray, link: int) -> Pose:
        """Where the frame of ``link`` (-1: the base) is when the joints are at ``positions``."""
        self._set(positions)
        if link < 0:
            position, orientation = self.client.getBasePositionAndOrientation(self.body)
        else:
            state = self.client.getLinkState(self.body, link, computeForwardKinematics=True)
            position, orientation = state[4], state[5]
        return np.array(position), np.array(orientation)

    def link_target(self, target: Pose) -> Pose:
        """The pose of link ``link`` that puts the tool frame at ``target``."""
        inverse = self.client.invertTransform(self.tool[0], self.tool[1])
        position, orientation = self.client.multiplyTransforms(
            target[0], target[1], inverse[0], inverse[1]
        )
        return np.array(position), np.array(orientation)

    def solve(
        self,
        target: Pose,
        seed: np.ndarray,
        position_tolerance: float = 0.002,
        orientation_tolerance: float = 0.05,
        rounds: int = 40,
    ) -> Solution:
        """Joint positions that put the tool frame at ``target``, starting from ``seed``.

        Each round runs PyBullet's solver from the previous round's answer (clipped to the
        joint limits), until within tolerance or ``STALL`` rounds bring no progress; the best
        answer is returned with its remaining error, so the caller decides whether the target
        was reachable.
        """
        link_position, link_orientation = self.link_target(target)
        current = np.clip(np.asarray(seed, dtype=float), self.lower, self.upper)
        best: Solution | None = None
        stalled = 0
        for _ in range(rounds):
            self._set(current)
            answer = self.client.calculateInverseKinematics(
                self.body,
                self.link,
                link_position.tolist(),
                link_orientation.tolist(),
                jointDamping=self._weights,
                maxNumIterations=20,
                residualThreshold=1e-6,
            )
            current = np.clip(np.array(answer), self.lower, self.upper)
            position, orientation = self.tool_pose(current)
            solution = Solution(
                current,
                exact.norm(position - target[0]),
                orientation_distance(orientation, target[1]),
            )
            if best is None or _score(solution) < _score(best) - 1e-5:
                best, stalled = solution, 0
            else:
                stalled += 1
            if solution.within(position_tolerance, orientation_tolerance) or stalled >= STALL:
                break
        assert best is not None
        return best


def _score(solution: Solution) -> float:
    # A centimetre of position counts as much as about 0.1 rad of orientation.
    return solution.position_error + 0.1 * solution.orientation_error
