"""The Franka Panda of ``pybullet_data``, on a pedestal behind the table: a second embodiment.

Its grasp is physical: the two fingers close on the object with a bounded force and hold it
by friction alone, so GRASP, PUSH or PULL with the object in hand and RELEASE run on contact
mechanics rather than on a constraint. It has no face: its expressions are the LED markers
of :mod:`sim.face` on a panel on a post beside its base, turned to the viewer.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from groundwork.native import native_output_silenced
from sim.embodiment import Embodiment
from sim.errors import UnknownHandError
from sim.face import Face
from sim.kinematics import Kinematics, Pose
from sim.motion import JointMove, Motion
from sim.physics import import_pybullet
from sim.world import World

BASE = (-0.22, -0.13)
"""(x, y) of the Panda's base: behind the table's near edge, in line with the object region."""

URDF = "franka_panda/panda.urdf"
GRASP_TARGET_LINK = 11
FINGERS = ("panda_finger_joint1", "panda_finger_joint2")
OPEN = 0.04
"""m each finger opens (8 cm between them)."""
FINGER_FORCE = 40.0
"""N each finger squeezes with at most."""
FINGER_SPEED = 0.1
"""m/s of the fingers."""
FINGER_FRICTION = 1.2
PANEL_SIDE = 0.28
"""m to the robot's left of the base where the panel of the face stands."""
PANEL_HEIGHT = 0.22
"""m above the table top of the panel's centre."""

_HOME = {
    "panda_joint1": 0.0, "panda_joint2": -0.3, "panda_joint3": 0.0, "panda_joint4": -2.2,
    "panda_joint5": 0.0, "panda_joint6": 1.9, "panda_joint7": 0.785,
    "panda_finger_joint1": OPEN, "panda_finger_joint2": OPEN,
}  # fmt: skip
_ARM = tuple(f"panda_joint{i}" for i in range(1, 8))


class Panda(Embodiment):
    """The Franka Panda, base at the table's height, acting with its two-finger gripper."""

    name = "panda"
    origin = BASE
    max_speed = 1.0
    # A wrist camera beside the gripper, looking along the fingers.
    camera_joint = "panda_joint7"
    camera_mount = ((0.03536, -0.03536, 0.137), (0.0, 0.0, -0.38268, 0.92388))

    def __init__(self, world: World, self_collision: bool = False, hand: str = "gripper") -> None:
        if hand != "gripper":
            raise UnknownHandError(f"the Panda holds with its gripper; it has no hand {hand!r}")
        self.self_collision = self_collision
        super().__init__(world)
        self.fingers = np.array([self.index[name] for name in FINGERS])
        for link in (*self.hand_links(), -1):
            self.client.changeDynamics(self.body, link, lateralFriction=FINGER_FRICTION)

    def _base(self) -> Pose:
        return np.array([*BASE, self.world.scene.table.height]), np.array((0.0, 0.0, 0.0, 1.0))

    def _flags(self) -> int:
        return self.client.URDF_USE_SELF_COLLISION if self.self_collision else 0

    def _load(self) -> int:
        pybullet = import_pybullet()
        height = self.world.scene.table.height
        half = (0.12, 0.12, height / 2)
        self.client.createMultiBody(
            baseMass=0,
            baseCollisionShapeIndex=self.client.createCollisionShape(
                pybullet.GEOM_BOX, halfExtents=half
            ),
            baseVisualShapeIndex=self.client.createVisualShape(
                pybullet.GEOM_BOX, halfExtents=half, rgbaColor=(0.3, 0.3, 0.32, 1.0)
            ),
            basePosition=(BASE[0] - 0.04, BASE[1], height / 2),
        )
        position, orientation = self._base()
        with native_output_silenced():
            return self.client.loadURDF(
                URDF,
                position.tolist(),
                orientation.tolist(),
                useFixedBase=True,
                flags=self._flags(),
            )

    def _kinematics(self) -> Kinematics:
        import pybullet_data

        damping = np.full(len(self.movable), 0.01)
        damping[[self.index[name] for name in FINGERS]] = 10.0
        return Kinematics(
            f"{pybullet_data.getDataPath()}/{URDF}",
            self._base(),
            0,
            GRASP_TARGET_LINK,
            (np.zeros(3), np.array((0.0, 0.0, 0.0, 1.0))),
            damping,
        )

    def _face(self) -> Face:
        # A panel of LEDs on a post beside the base, turned to the viewer, where the arm,
        # working in front of the base, does not hide it.
        pybullet = import_pybullet()
        height = self.world.scene.table.height
        centre = np.array([BASE[0] - 0.02, BASE[1] + PANEL_SIDE, height + PANEL_HEIGHT])
        towards = np.asarray(self.world.scene.viewer) - centre
        yaw = math.atan2(towards[1], towards[0])
        pitch = math.atan2(towards[2], math.hypot(towards[0], towards[1]))
        turn = self.client.getQuaternionFromEuler((0.0, -pitch, yaw))
        self.client.createMultiBody(
            baseMass=0,
            baseVisualShapeIndex=self.client.createVisualShape(
                pybullet.GEOM_BOX, halfExtents=(0.01, 0.07, 0.06), rgbaColor=(0.1, 0.1, 0.12, 1)
            ),
            basePosition=centre.tolist(),
            baseOrientation=turn,
        )
        front = self.client.multiplyTransforms(centre.tolist(), turn, (0.012, 0.0, 0.0), turn)
        base = self.client.getBasePositionAndOrientation(self.body)
        inverse = self.client.invertTransform(*base)
        offset = self.client.multiplyTransforms(inverse[0], inverse[1], front[0], turn)
        return Face(self.client, self.body, -1, offset, scale=1.5)

    def _forces(self) -> np.ndarray:
        return np.array(
            [
                FINGER_FORCE if name in FINGERS else self.client.getJointInfo(self.body, int(j))[10]
                for name, j in zip(self.names, self.movable, strict=True)
            ]
        )

    def home_posture(self) -> dict[str, float]:
        return dict(_HOME)

    def arm_joints(self) -> tuple[str, ...]:
        return _ARM

    def hand_links(self) -> tuple[int, ...]:
        return (8, 9, 10)

    def palm_down(self, yaw: float) -> np.ndarray:
        """The gripper pointing down, its fingers closing across ``yaw`` + 90 degrees."""
        return np.array(self.client.getQuaternionFromEuler((np.pi, 0.0, yaw - np.pi / 4)))

    def hand_orientations(self, use: str, direction: float) -> list[np.ndarray]:
        if use == "grasp" and self.world.object is not None:
            # Fingers closing across two faces of the object, as it now lies.
            orientation = self.client.getBasePositionAndOrientation(self.world.object)[1]
            spin = self.client.getEulerFromQuaternion(orientation)[2]
            return [self.palm_down(spin + turn * np.pi / 2) for turn in (0, 1, -1, 2)]
        return [self.palm_down(direction + turn * np.pi / 4) for turn in (0, 2, 1, -1)]

    def away_pose(self) -> Pose:
        return np.array([BASE[0] + 0.62, BASE[1] - 0.05, 0.75]), self.palm_down(0.0)

    def toward_pose(self) -> Pose:
        return np.array([BASE[0] + 0.32, BASE[1], 0.80]), self.palm_down(0.0)

    def grasp_descent(self, half: float) -> tuple[float, Callable[[], bool] | None]:
        # The fingertips go down around the object to below its middle; no early stop.
        return min(2 * half - 0.01, 0.025), None

    def _fingers_to(self, description: str, opening: float) -> list[Motion]:
        current = self.targets[self.fingers]
        path = np.array([current, np.full(len(self.fingers), opening)])
        return [JointMove(description, self.fingers, path, FINGER_SPEED, min_duration=0.4)]

    def open_hand(self) -> list[Motion]:
        return self._fingers_to("open the fingers", OPEN)

    def close_hand(self) -> list[Motion]:
        return self._fingers_to("close the fingers", 0.0)

    def _finger_contacts(self) -> int:
        if self.world.object is None:
            return 0
        return sum(
            bool(self.client.getContactPoints(self.body, self.world.object, int(link), -1))
            for link in self.movable[self.fingers]
        )

    def holding(self) -> bool:
        # Both fingers squeeze the object: it is held by friction.
        return self.targets[self.fingers].max() < OPEN / 2 and self._finger_contacts() == 2

    def hand_closed(self) -> bool:
        opening = self.joint_positions()[self.fingers]
        closed_on_nothing = opening.max() < 0.002
        return self.targets[self.fingers].max() < OPEN / 2 and (
            closed_on_nothing or self._finger_contacts() == 2
        )
