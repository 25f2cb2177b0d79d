"""The iCub, seated at the table: the full-body ``iCubGazeboV2_7`` of ``icub-models``.

Loaded with its fixed links merged (32 joints: legs, torso, neck, two 7-joint arms), a fixed
base at the pelvis, legs bent as if seated on a stool and kept out of collisions. The right arm
acts; inverse kinematics moves it with the torso (torso joints weighed to move little).

The model has no finger joints: closing the hand sets its state and, when the hand touches the
object, fixes the object to the palm by a constraint (iCub's grasp would close the fingers
around it); opening the hand removes that constraint. The face is the LED markers of
:mod:`sim.face` on the head.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from sim.assets import prepared_icub_urdf
from sim.embodiment import Embodiment
from sim.face import Face
from sim.kinematics import Kinematics, Pose
from sim.motion import Instant, Motion
from sim.physics import native_output_silenced
from sim.world import World

PELVIS_HEIGHT = 0.60
"""m: height of iCub's root link (its pelvis), seated."""

# iCub's own palm frame (r_hand_dh_frame) in the r_hand link frame, from the URDF.
PALM_OFFSET = (-0.05765429784284365, -0.0055568, 0.013693832308330513)
PALM_RPY = (-1.5707963267948963, -0.2617993198271562, 3.141592653589793)

GRIP_FORCE = 40.0
"""N: the most the grasp constraint pulls to hold the object to the palm."""

_HOME = {
    "r_hip_pitch": 1.45, "l_hip_pitch": 1.45, "r_knee": -1.45, "l_knee": -1.45,
    "torso_pitch": -0.1,
    "r_shoulder_pitch": -0.4, "r_shoulder_roll": 1.0, "r_shoulder_yaw": 0.3, "r_elbow": 1.5,
    "r_wrist_prosup": 0.3, "r_wrist_pitch": 0.2, "r_wrist_yaw": -0.2,
    "l_shoulder_pitch": 0.1, "l_shoulder_roll": 0.35, "l_shoulder_yaw": 0.0, "l_elbow": 0.5,
}  # fmt: skip

_ARM = (
    "torso_pitch", "torso_roll", "torso_yaw",
    "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",
    "r_wrist_prosup", "r_wrist_pitch", "r_wrist_yaw",
)  # fmt: skip


def _torque(name: str) -> float:
    if "hip" in name or "knee" in name or "ankle" in name or name.startswith("torso"):
        return 80.0
    if "shoulder" in name or "elbow" in name:
        return 30.0
    return 10.0


class ICub(Embodiment):
    """iCub at the table, acting with its right arm."""

    name = "icub"
    origin = (0.0, 0.0)
    max_speed = 1.2
    # The eyes, in the head: in front at eye height, looking down at the work area.
    camera_joint = "neck_yaw"
    # Weighing reads the elbow, as iCub's upper-arm force-torque sensor sees the forearm, the
    # hand and what they hold (a held object may rest against the forearm).
    force_sensor_joint = "r_elbow"
    camera_mount = ((0.0, 0.1277, 0.1117), (-0.21428, -0.55376, 0.79574, -0.11929))

    def __init__(self, world: World, self_collision: bool = False) -> None:
        self.self_collision = self_collision
        self.grip: int | None = None
        self.closed = False
        super().__init__(world)
        for joint, name in zip(self.movable, self.names, strict=True):
            if "hip" in name or "knee" in name or "ankle" in name:
                self.client.setCollisionFilterGroupMask(self.body, int(joint), 0, 0)

    def _flags(self) -> int:
        flags = self.client.URDF_MERGE_FIXED_LINKS
        if self.self_collision:
            flags |= (
                self.client.URDF_USE_SELF_COLLISION
                | self.client.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS
            )
        return flags

    def _base(self) -> Pose:
        return np.array([0.0, 0.0, PELVIS_HEIGHT]), np.array(
            self.client.getQuaternionFromEuler((0.0, 0.0, np.pi))
        )

    def _load(self) -> int:
        position, orientation = self._base()
        with native_output_silenced():
            return self.client.loadURDF(
                str(prepared_icub_urdf()),
                position.tolist(),
                orientation.tolist(),
                useFixedBase=True,
                flags=self._flags(),
            )

    def _kinematics(self) -> Kinematics:
        damping = np.full(len(self.movable), 0.01)
        damping[self.index["torso_pitch"]] = 0.02
        damping[self.index["torso_roll"]] = 0.5
        damping[self.index["torso_yaw"]] = 0.5
        twin = Kinematics(
            str(prepared_icub_urdf(visuals=False)),
            self._base(),
            self.client.URDF_MERGE_FIXED_LINKS,
            int(self.movable[self.index["r_wrist_yaw"]]),
            (np.array(PALM_OFFSET), np.array(self.client.getQuaternionFromEuler(PALM_RPY))),
            damping,
        )
        return twin

    def _face(self) -> Face:
        head = int(self.movable[self.index["neck_yaw"]])
        state = self.client.getLinkState(self.body, head, computeForwardKinematics=True)
        low, high = self.client.getAABB(self.body, head)
        # The face frame: on the front of the head (found by a ray) at mouth height, looking
        # along +x at the home posture; kept in the head's frame so that it follows the head.
        mouth = low[2] + 0.3 * (high[2] - low[2])
        hit = self.client.rayTest((high[0] + 0.1, 0.0, mouth), (low[0], 0.0, mouth))[0]
        face_world = ((hit[3][0] + 0.003, 0.0, mouth), (0.0, 0.0, 0.0, 1.0))
        inverse = self.client.invertTransform(state[4], state[5])
        offset = self.client.multiplyTransforms(inverse[0], inverse[1], *face_world)
        return Face(self.client, self.body, head, offset)

    def _forces(self) -> np.ndarray:
        return np.array([_torque(name) for name in self.names])

    def home_posture(self) -> dict[str, float]:
        return dict(_HOME)

    def arm_joints(self) -> tuple[str, ...]:
        return _ARM

    def head_joints(self) -> tuple[str, ...]:
        return ("neck_pitch", "neck_yaw")

    def trunk_joints(self) -> tuple[str, ...]:
        return ("torso_pitch",)

    def hand_links(self) -> tuple[int, ...]:
        return (int(self.movable[self.index["r_wrist_yaw"]]),)

    def palm_down(self, yaw: float, tilt: float = 0.0) -> np.ndarray:
        """The palm turned down, fingers along ``yaw`` and tipped down by ``tilt`` (rad)."""
        # The palm frame's z leaves the palm, its x runs along the fingers.
        down = self.client.getQuaternionFromEuler((np.pi, 0.0, yaw))
        tip = self.client.getQuaternionFromEuler((0.0, -tilt, 0.0))
        return np.array(self.client.multiplyTransforms((0, 0, 0), down, (0, 0, 0), tip)[1])

    def hand_orientations(self, use: str, direction: float) -> list[np.ndarray]:
        # The right arm reaches near the body with the fingers pointing left of the work
        # direction, and far with the fingers along it. Pulling, the forearm must pass over
        # the object: the fingers tip down to raise the wrist.
        if use == "pull":
            turns, tilts = (0, 1, 2, 3, 4), (0.0, 0.35, 0.7)
        else:
            turns, tilts = (4, 3, 2, 1, 0, 5), (0.0,)
        return [
            self.palm_down(direction + turn * np.pi / 8, tilt) for tilt in tilts for turn in turns
        ]

    def away_pose(self) -> Pose:
        return np.array([0.34, -0.20, PELVIS_HEIGHT + 0.08]), self.palm_down(-0.4)

    def toward_pose(self) -> Pose:
        return np.array([0.20, -0.17, PELVIS_HEIGHT + 0.12]), self.palm_down(0.9)

    def open_hand(self) -> list[Motion]:
        return [Instant("open the hand", self._open)]

    def close_hand(self) -> list[Motion]:
        return [Instant("close the hand", self._close)]

    def _let_go(self) -> None:
        self._open()

    def _open(self) -> None:
        if self.grip is not None:
            self.client.removeConstraint(self.grip)
            self.grip = None
        self.closed = False

    def _close(self) -> None:
        self.closed = True
        if self.grip is not None or not self.touching():
            return
        assert self.world.object is not None
        hand = self.hand_links()[0]
        state = self.client.getLinkState(self.body, hand, computeForwardKinematics=True)
        position, orientation = self.client.getBasePositionAndOrientation(self.world.object)
        inverse = self.client.invertTransform(state[0], state[1])
        relative = self.client.multiplyTransforms(inverse[0], inverse[1], position, orientation)
        self.grip = self.client.createConstraint(
            self.body,
            hand,
            self.world.object,
            -1,
            self.client.JOINT_FIXED,
            (0, 0, 0),
            relative[0],
            (0, 0, 0),
            relative[1],
        )
        self.client.changeConstraint(self.grip, maxForce=GRIP_FORCE)

    def grasp_descent(self, half: float) -> tuple[float, Callable[[], bool] | None]:
        # The palm comes down on the object's top and stops at the touch.
        return 0.01, self.touching

    def holding(self) -> bool:
        return self.grip is not None

    def hand_closed(self) -> bool:
        return self.closed

    def hand_note(self) -> str:
        return "iCub's model has no finger joints: the hand state was set"
