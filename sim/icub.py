"""The iCub, seated at the table: the full-body ``iCubGazeboV2_7`` of ``icub-models``.

Loaded with its fixed links merged (31 joints: torso, neck, two 7-joint arms, the 11 of the
hand), a fixed base at the pelvis, the legs frozen bent as if seated on a stool, out of
collisions (:data:`sim.assets.SEATED`). The right arm acts; inverse kinematics moves it with
the torso (torso joints weighed to move little).

The right hand is the fingered ``left_hand_mk3`` of ``icub-models``, mirrored and grafted
(:mod:`sim.assets`, :mod:`sim.hand`): it opens, pre-shapes and closes in joint space and holds
the object by contact and friction alone. With ``hand="magnet"`` (an explicit option, never the
default) closing the hand also fixes a touched object to the palm by a constraint, as the
earlier rigid-hand simulation did; every episode run so says so. The face is the LED markers of
:mod:`sim.face` on the head.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from groundwork.native import native_output_silenced
from sim.assets import DH_IN_PARENT, prepared_icub_urdf
from sim.embodiment import Embodiment
from sim.errors import UnknownHandError
from sim.face import Face
from sim.hand import (
    FINGER_TORQUE,
    FINGERS,
    GRIP_PRELOAD,
    HANDS,
    POSES,
    ROLLING_SHAPES,
    Hand,
    joint_name,
)
from sim.kinematics import Kinematics, Pose
from sim.motion import Instant, Motion
from sim.preshape import grasp_for, grasps, known_object
from sim.scene import Point, Scene
from sim.world import World

PELVIS_HEIGHT = 0.60
"""m: height of iCub's root link (its pelvis), seated."""

GRIP_FORCE = 40.0
"""N: the most the magnet grasp's constraint pulls to hold the object to the palm."""

PALM_SURFACE = -0.01
"""m: the palm's surface along the palm frame's z (its outward normal), in world z when the palm
faces down."""

WALL_MARGIN = 0.008
"""m the wrap grasp's thumb wall stays above the table as the hand comes down."""

UP = np.array([0.0, 0.0, 1.0])


# The left arm is raised out to the side, the elbow bent: hanging at the side, 5 cm clear of the
# table at home, a lean to reach near the body (RECEIVE after PULL) pressed its forearm onto the
# table's edge, where it chattered in stick-slip contact and a STOP found it moving. Raised so,
# it stays 12.3 cm clear of the table in every posture the planner tried for RECEIVE, GIVE and
# balls at the table's near and far reach; the planner refuses a posture that would bring it
# within 3 mm (Embodiment.blocked).
_HOME = {
    "torso_pitch": -0.1,
    "r_shoulder_pitch": -0.4, "r_shoulder_roll": 1.0, "r_shoulder_yaw": 0.3, "r_elbow": 1.5,
    "r_wrist_prosup": 0.3, "r_wrist_pitch": 0.2, "r_wrist_yaw": -0.2,
    "l_shoulder_pitch": -0.5, "l_shoulder_roll": 1.8, "l_shoulder_yaw": 0.0, "l_elbow": 0.9,
}  # fmt: skip

_ARM = (
    "torso_pitch", "torso_roll", "torso_yaw",
    "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",
    "r_wrist_prosup", "r_wrist_pitch", "r_wrist_yaw",
)  # fmt: skip


def _torque(name: str) -> float:
    if name.startswith("r_hand_"):
        return FINGER_TORQUE
    if name.startswith("torso"):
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

    def __init__(self, world: World, self_collision: bool = False, hand: str = "fingers") -> None:
        if hand not in HANDS:
            raise UnknownHandError(f"iCub has no hand {hand!r}; choose from {', '.join(HANDS)}")
        self.self_collision = self_collision
        self.hand_kind = hand
        self.grip: int | None = None
        super().__init__(world)
        self.hand = Hand(self)

    @property
    def magnet(self) -> bool:
        """Whether closing the hand also fixes a touched object to the palm (``hand="magnet"``)."""
        return self.hand_kind == "magnet"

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
        damping[[i for i, name in enumerate(self.names) if name.startswith("r_hand_")]] = 10.0
        # Where the arm alone falls short (near the body, or far and low), the torso also turns
        # and leans to the side: 0.5 keeps its roll and yaw nearly still, this lets them move.
        lean = damping.copy()
        lean[[self.index["torso_roll"], self.index["torso_yaw"]]] = 0.05
        position, rpy = DH_IN_PARENT
        twin = Kinematics(
            str(prepared_icub_urdf(visuals=False)),
            self._base(),
            self.client.URDF_MERGE_FIXED_LINKS,
            int(self.movable[self.index["r_wrist_yaw"]]),
            (np.array(position), np.array(self.client.getQuaternionFromEuler(rpy))),
            damping,
            lean,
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
        # The hand starts open.
        return _HOME | {joint_name(short): value for short, value in POSES["open"].items()}

    def arm_joints(self) -> tuple[str, ...]:
        return _ARM

    def idle_joints(self) -> tuple[str, ...]:
        return tuple(name for name in self.names if name.startswith("l_"))

    def head_joints(self) -> tuple[str, ...]:
        return ("neck_pitch", "neck_yaw")

    def trunk_joints(self) -> tuple[str, ...]:
        return ("torso_pitch",)

    def hand_links(self) -> tuple[int, ...]:
        palm = (int(self.movable[self.index["r_wrist_yaw"]]),)
        return palm + tuple(
            int(joint)
            for joint, name in zip(self.movable, self.names, strict=True)
            if name.startswith("r_hand_")
        )

    def palm_down(self, yaw: float, tilt: float = 0.0) -> np.ndarray:
        """The palm turned down, fingers along ``yaw`` and tipped down by ``tilt`` (rad)."""
        # The palm frame's z leaves the palm, its x runs along the fingers.
        down = self.client.getQuaternionFromEuler((np.pi, 0.0, yaw))
        tip = self.client.getQuaternionFromEuler((0.0, -tilt, 0.0))
        return np.array(self.client.multiplyTransforms((0, 0, 0), down, (0, 0, 0), tip)[1])

    def hand_orientations(self, use: str, direction: float) -> list[np.ndarray]:
        # The right arm reaches near the body with the fingers pointing left of the work
        # direction, and far with the fingers along it. Pulling, the forearm must pass over
        # the object: the fingers tip down to raise the wrist. Grasping a cube, the fingers
        # close across two opposite faces, as it now lies.
        if use == "pull":
            turns, tilts = (0, 1, 2, 3, 4), (0.0, 0.35, 0.7)
        else:
            turns, tilts = (4, 3, 2, 1, 0, 5), (0.0,)
        yaws = [direction + turn * np.pi / 8 for turn in turns]
        spec = self.world.target
        if use == "grasp" and spec is not None and spec.shape in ("cube", "box"):
            assert self.world.object is not None
            orientation = self.client.getBasePositionAndOrientation(self.world.object)[1]
            spin = self.client.getEulerFromQuaternion(orientation)[2]
            yaw = grasp_for(self).cube_yaw
            faces = [spin + yaw + k * np.pi / 2 for k in range(4)]
            # The other turns stay as fallbacks for where none of these is reachable.
            yaws = sorted(faces, key=lambda yaw: abs(_wrap(yaw - yaws[0]))) + yaws
        return [self.palm_down(yaw, tilt) for tilt in tilts for yaw in yaws]

    def away_pose(self) -> Pose:
        return np.array([0.34, -0.20, PELVIS_HEIGHT + 0.08]), self.palm_down(-0.4)

    def toward_pose(self) -> Pose:
        return np.array([0.20, -0.17, PELVIS_HEIGHT + 0.12]), self.palm_down(0.9)

    def open_hand(self) -> list[Motion]:
        motions = [
            self._full_torque(),
            *self.hand.sequence(grasp_for(self).opened, "open the hand"),
        ]
        return [Instant("let go", self._let_go), *motions] if self.magnet else motions

    def close_hand(self) -> list[Motion]:
        return self._closing([("close the hand", POSES["close"])])

    def let_go_hand(self) -> list[Motion]:
        # The thumb the object blocks stays flexed as the fingers open (the opening is done
        # when every joint is at its target or blocked), and with the fingers' friction it
        # pinches the object against the palm: the hand rose with it. It swings out to the
        # palm's plane instead (as the approach pre-shape holds it), off the object. Not off a
        # ball: swung out fast beside a ball on the table, the thumb flicked it off.
        grasp = grasp_for(self)
        known = known_object(self)
        pose = dict(grasp.opened)
        if known is not None and known[0] not in ROLLING_SHAPES:
            thumb = ("metacarpus", "thumb_proximal", "thumb_distal")
            pose |= {joint: POSES["approach"][joint] for joint in thumb}
        motions = [self._full_torque(), *self.hand.sequence(pose, "let go of the object")]
        return [Instant("let go", self._let_go), *motions] if self.magnet else motions

    def preshape_hand(self) -> list[Motion]:
        grasp = grasp_for(self)
        motions = [
            self._full_torque(),
            *self.hand.sequence(grasp.preshape, f"pre-shape the hand ({grasp.name} grasp)"),
        ]
        return [Instant("let go", self._let_go), *motions] if self.magnet else motions

    def grasp_hand(self) -> list[Motion]:
        grasp = grasp_for(self)
        motions = self._closing(grasp.closing, grasp.preload)
        if grasp.squeeze is None:
            return motions
        squeeze = grasp.squeeze
        return [*motions, Instant("hold with the fingers' squeeze torque",
                                  lambda: self._finger_torque(squeeze))]  # fmt: skip

    def _full_torque(self) -> Motion:
        return Instant("the fingers' full torque", self.hand.free)

    def _finger_torque(self, torque: float) -> None:
        """Set the torque of the fingers' motors (not the thumb's), but for the joints the
        settled grip holds where they stopped."""
        fingers = tuple(f"r_hand_{finger}" for finger in FINGERS)
        for i, held in zip(self.hand.joints, self.hand.held, strict=True):
            if self.names[i].startswith(fingers) and not held:
                self.forces[i] = torque

    def _closing(
        self, poses: Sequence[tuple[str, Mapping[str, float]]], preload: float = GRIP_PRELOAD
    ) -> list[Motion]:
        """The hand sequence through ``poses``, the grip settled with ``preload``, then (magnet)
        the object fixed to the palm."""
        motions = self.hand.closing(poses, preload)
        if not self.magnet:
            return motions
        return [*motions, Instant("fix the object to the palm", self._fix)]

    def restart(
        self, scene: Scene, starts: dict[str, Point] | None, target: str | None = None
    ) -> None:
        self.forces = self._forces()
        super().restart(scene, starts, target)
        self.hand.free()
        self.hand.prepare_object()

    def _let_go(self) -> None:
        if self.grip is not None:
            self.client.removeConstraint(self.grip)
            self.grip = None

    def _fix(self) -> None:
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
        # The open hand comes down over the object, thumb and fingers beside it, until the palm
        # touches its top: its lowest point (the thumb) goes that far below the top.
        # The wrap stops at any touch: a ball pressed down by a finger squirts away. Its thumb
        # wall stops short of the table: pressed on the table, it tipped the hand over and slid
        # it along, and the hook then pushed a small ball out instead of around it.
        grasp = grasp_for(self)
        depth = self.extent(self.palm_down(0.0), -UP) - PALM_SURFACE + 0.01
        if grasp.name == "wrap":
            depth = min(depth, 2 * half - WALL_MARGIN)
        return depth, self.palm_touching if grasp.palm_stop else self.touching

    def grasp_count(self) -> int:
        known = known_object(self)
        return len(grasps(*known)) if known is not None else 1

    def grasp_point(self) -> np.ndarray:
        return np.array(grasp_for(self).point)

    def palm_touching(self) -> bool:
        """Whether the palm touches the object."""
        if self.world.object is None:
            return False
        return any(
            self.client.getContactPoints(self.body, self.world.object, link, -1)
            for link in self.hand.palm_links()
        )

    def holding(self) -> bool:
        if self.magnet:
            return self.grip is not None
        return self.hand.grip(weigh=False).holds

    def hand_closed(self) -> bool:
        return self.hand.at("close") or self.hand.grip(weigh=False).holds

    def hand_contacts(self) -> str:
        if self.magnet:
            return super().hand_contacts()
        return self.hand.grip().describe()

    def hand_note(self) -> str:
        if self.magnet:
            return "magnet hand: a touched object is fixed to the palm by a constraint"
        return ""


def _wrap(angle: float) -> float:
    """``angle`` in (-pi, pi]."""
    return float((angle + np.pi) % (2 * np.pi) - np.pi)
