"""The embodiment interface: a robot in the world, its arm, hand and face, as motor programs see
it. iCub (:mod:`sim.icub`) and the Franka Panda (:mod:`sim.panda`) implement it; the motor
programs (:mod:`sim.programs`) are written once against it.

Poses are in the world frame; the tool frame is the point of the hand that reaches targets
(iCub's palm frame, the Panda's point between the fingertips). Orientations of the hand come
from the embodiment, for each way a program uses the hand (from above, pushing, pulling).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from sim import exact
from sim.face import Face
from sim.gaze import Gaze
from sim.kinematics import Kinematics, Pose
from sim.motion import JointMove, Motion
from sim.scene import Point, Scene
from sim.world import World

LINE_STEP = 0.01
"""m between the waypoints of a straight-line move of the hand."""

REACH_TOLERANCE = 0.005
"""m: inverse kinematics farther than this from a target means the target is out of reach."""

ORIENTATION_TOLERANCE = 0.1
"""rad: the same, for the hand's orientation."""


CONTACT_MARGIN = 0.003
"""m: planned postures keep the arm this far from the table and the object."""


class Unreachable(Exception):
    """A hand target the arm cannot reach; the motor program turns it into a failed outcome.
    ``crowded``: what is in the way is another object of the scene (a neighbour)."""

    def __init__(self, message: str, crowded: bool = False) -> None:
        super().__init__(message)
        self.crowded = crowded


@dataclass(frozen=True)
class Step:
    """A target of the hand: reach ``target`` within ``tolerance`` (m), or stop early as soon
    as ``until`` holds (e.g. on contact)."""

    description: str
    target: Pose
    until: Callable[[], bool] | None = None
    tolerance: float = 0.01
    approach: bool = False
    """The hand must stay clear of the object all the way (it is not meant to touch it yet)."""
    speed: float | None = None
    """rad/s: the peak joint speed of this step's move; None: the embodiment's ``max_speed``."""


class Embodiment(ABC):
    """A robot loaded into ``world`` at its home posture, motors holding that posture."""

    name: ClassVar[str]
    origin: ClassVar[tuple[float, float]]
    """(x, y) from which the object's distance is measured (further: push; nearer: pull)."""
    max_speed: ClassVar[float] = 1.0
    """rad/s: the peak joint speed of arm moves."""
    camera_joint: ClassVar[str]
    """The movable joint whose child link carries the robot's camera (PERCEIVE looks with it)."""
    force_sensor_joint: ClassVar[str | None] = None
    """The joint whose force-torque sensor PERCEIVE weighs with; None: the joint where the
    hand meets the arm. Everything below it (and what it holds) weighs on it."""
    camera_mount: ClassVar[tuple[tuple[float, float, float], tuple[float, float, float, float]]]
    """The camera in that link's frame: position and quaternion of a frame whose z is the
    optical axis, x the image's right and y its down."""
    hand_kind: str = "gripper"
    """How the hand holds (named in every episode): by contact, or iCub's ``magnet``."""
    seen: tuple[str, float] | None = None
    """The object's shape and size (m) as the robot's camera measured them (PERCEIVE sets it);
    None until it looks, and again at the start of each episode. A hand that chooses its grasp
    by the object chooses by this when set (:mod:`sim.preshape`)."""
    grasp_attempt: int = 0
    """Which of the hand's ways of taking hold of the object GRASP is using (0: the first of
    :meth:`grasp_count`); GRASP sets it, and it stays while the object is held."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.client: Any = world.client
        self.body = self._load()
        count = self.client.getNumJoints(self.body)
        self.movable = np.array(
            [
                j
                for j in range(count)
                if self.client.getJointInfo(self.body, j)[2] != self.client.JOINT_FIXED
            ]
        )
        self.names = [self.client.getJointInfo(self.body, j)[1].decode() for j in self.movable]
        self.index = {name: i for i, name in enumerate(self.names)}
        self.targets = np.zeros(len(self.movable))
        for name, value in self.home_posture().items():
            self.targets[self.index[name]] = value
        for joint, value in zip(self.movable, self.targets, strict=True):
            self.client.resetJointState(self.body, int(joint), float(value))
        self.home_targets = self.targets.copy()
        self.forces = self._forces()
        self.arm = np.array([self.index[name] for name in self.arm_joints()])
        self.idle_links = [int(self.movable[self.index[name]]) for name in self.idle_joints()]
        self.kinematics = self._kinematics()
        self.kinematics.add_obstacles(world)
        self.face = self._face()
        self.gaze = Gaze(self, self.head_joints(), self.trunk_joints())
        self.apply()

    # What each embodiment provides.

    @abstractmethod
    def _load(self) -> int:
        """Load the robot into the world; its body id."""

    @abstractmethod
    def _kinematics(self) -> Kinematics:
        """The kinematic twin used for inverse kinematics."""

    @abstractmethod
    def _face(self) -> Face:
        """Where the robot shows its expressions."""

    @abstractmethod
    def _forces(self) -> np.ndarray:
        """The maximum motor force or torque of each movable joint."""

    @abstractmethod
    def home_posture(self) -> dict[str, float]:
        """Joint positions of the home posture (joints not named stay at 0)."""

    @abstractmethod
    def arm_joints(self) -> tuple[str, ...]:
        """The joints that inverse kinematics moves (trunk and acting arm)."""

    @abstractmethod
    def hand_links(self) -> tuple[int, ...]:
        """Links whose contact with the object counts as the hand touching it."""

    @abstractmethod
    def hand_orientations(self, use: str, direction: float) -> list[np.ndarray]:
        """Hand quaternions to try, best first, for ``use`` ("grasp", "push" or "pull") when
        the hand works along horizontal ``direction`` (rad, 0 is +x)."""

    @abstractmethod
    def away_pose(self) -> Pose:
        """MOVE_ARM_AWAY's target: the hand stretched out, away from the body."""

    @abstractmethod
    def toward_pose(self) -> Pose:
        """MOVE_ARM_TOWARD's target: the hand drawn in, toward the body."""

    @abstractmethod
    def open_hand(self) -> list[Motion]:
        """Motions that open the hand (and so let go of anything held)."""

    @abstractmethod
    def close_hand(self) -> list[Motion]:
        """Motions that close the hand (and so take hold of an object between the fingers)."""

    @abstractmethod
    def holding(self) -> bool:
        """Whether the object is held by the hand now."""

    @abstractmethod
    def hand_closed(self) -> bool:
        """Whether the hand is closed (fingers at their closed target or closed on an object)."""

    @abstractmethod
    def grasp_descent(self, half: float) -> tuple[float, Callable[[], bool] | None]:
        """How far below the top of an object of half-size ``half`` the hand's lowest point
        goes down to grasp it, and the condition that stops the descent early (if any)."""

    def idle_joints(self) -> tuple[str, ...]:
        """The joints of the arm that does not act (it keeps its posture while the other
        works); none if the robot has one arm."""
        return ()

    def head_joints(self) -> tuple[str, ...]:
        """The neck joints that turn the face (pitch, then yaw); none if the face is fixed."""
        return ()

    def trunk_joints(self) -> tuple[str, ...]:
        """Joints that straighten the trunk when the neck alone cannot turn the face enough."""
        return ()

    def hand_contacts(self) -> str:
        """What of the hand touches the object now, in words (for outcome reasons)."""
        count = (
            sum(
                len(self.client.getContactPoints(self.body, self.world.object, link, -1))
                for link in self.hand_links()
            )
            if self.world.object is not None
            else 0
        )
        return f"{count} contact points of the hand on the object"

    def hand_load(self) -> float:
        """N: the upward force the hand's contacts exert on the object now (normal and friction
        forces summed); held still, the object's weight. Divide by g for its mass."""
        if self.world.object is None:
            return 0.0
        total = 0.0
        for link in self.hand_links():
            for point in self.client.getContactPoints(self.body, self.world.object, link, -1):
                # contactNormalOnB points from the object to the hand: the hand pushes the
                # object along minus it; friction acts along its two directions.
                force = -np.array(point[7]) * point[9]
                force -= np.array(point[11]) * point[10] + np.array(point[13]) * point[12]
                total += float(force[2])
        return total

    def let_go_hand(self) -> list[Motion]:
        """Motions that open the hand around the object it has set down (RELEASE):
        ``open_hand`` unless the hand must free a digit the object blocks."""
        return self.open_hand()

    def preshape_hand(self) -> list[Motion]:
        """Motions that shape the hand for the grasp before it comes down around the object
        (GRASP): ``open_hand`` unless the hand has its own grasps."""
        return self.open_hand()

    def grasp_hand(self) -> list[Motion]:
        """Motions that close the hand around the object to grasp it (GRASP, once the hand is
        down around it): ``close_hand`` unless the hand has its own grasps."""
        return self.close_hand()

    def grasp_count(self) -> int:
        """How many ways the hand has of taking hold of the object, tried in turn by GRASP
        (each after the one before left the object on the table): one unless the hand says."""
        return 1

    def grasp_point(self) -> np.ndarray:
        """Where the object's centre goes in the tool frame (x, y) when the hand closes on it
        (between thumb and fingers); the tool frame's origin unless the hand says otherwise."""
        return np.zeros(2)

    def hand_note(self) -> str:
        """What the hand programs' outcome should add about how the hand works (may be empty)."""
        return ""

    def _let_go(self) -> None:
        """Drop whatever holds the object other than contact (a constraint): a new episode
        starts with nothing in hand. Nothing to do for a hand that holds by contact only."""
        return None

    def restart(
        self, scene: Scene, starts: dict[str, Point] | None, target: str | None = None
    ) -> None:
        """Start a new episode in the same world: the world back to its remembered state with
        ``scene``'s objects at ``starts`` (``target`` the one acted on), the robot at home, the
        face neutral; the episode then runs exactly as in a newly built world."""
        self._let_go()
        self.seen = None
        self.grasp_attempt = 0
        self.world.restart(scene, starts, target)
        self.targets = self.home_targets.copy()
        self.kinematics.set_objects(self.world)
        self.face.reset()
        self.apply()

    # Shared machinery.

    def close(self) -> None:
        """Release the kinematic twin's PyBullet client."""
        self.kinematics.close()

    def apply(self) -> None:
        """Send the joint targets to the motors (position control, bounded force)."""
        self.client.setJointMotorControlArray(
            self.body,
            self.movable.tolist(),
            self.client.POSITION_CONTROL,
            targetPositions=self.targets.tolist(),
            forces=self.forces.tolist(),
        )

    def joint_positions(self) -> np.ndarray:
        """Measured positions of the movable joints."""
        states = self.client.getJointStates(self.body, self.movable.tolist())
        return np.array([state[0] for state in states])

    def joint_velocities(self) -> np.ndarray:
        """Measured velocities of the movable joints."""
        states = self.client.getJointStates(self.body, self.movable.tolist())
        return np.array([state[1] for state in states])

    def tool_pose(self) -> Pose:
        """Where the tool frame is now (measured)."""
        return self.kinematics.tool_pose(self.joint_positions())

    def camera_pose(self) -> Pose:
        """Where the robot's camera is now and how it is turned (world frame)."""
        link = int(self.movable[self.index[self.camera_joint]])
        state = self.client.getLinkState(self.body, link, computeForwardKinematics=True)
        position, orientation = self.client.multiplyTransforms(
            state[4], state[5], *self.camera_mount
        )
        return np.array(position), np.array(orientation)

    def touching(self) -> bool:
        """Whether any hand link is in contact with the object."""
        if self.world.object is None:
            return False
        return any(
            self.client.getContactPoints(self.body, self.world.object, link, -1)
            for link in self.hand_links()
        )

    def extent(
        self, orientation: np.ndarray, axis: np.ndarray, below: float | None = None
    ) -> float:
        """How far the hand reaches from the tool frame along world ``axis`` (a unit vector)
        when held at ``orientation``: the support of its collision hulls, the fingers as they
        are now. With ``below``, only the part of the hand at most that high above the tool
        frame counts (what meets an object of that height)."""
        rotation = np.array(self.client.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        points = exact.matmul(self._hand_hull(), rotation.T)
        if below is not None:
            points = points[points[:, 2] <= below]
        return float(exact.matmul(points, axis).max())

    def _hand_hull(self) -> np.ndarray:
        """The vertices of the hand links' collision hulls in the tool frame."""
        tool_position, tool_orientation = self.tool_pose()
        to_tool = _matrix(self.client, tool_orientation).T
        points = []
        for link in self.hand_links():
            state = self.client.getLinkState(self.body, link, computeForwardKinematics=True)
            # getMeshData gives the vertices in the link's centre-of-mass frame.
            vertices = np.array(self.client.getMeshData(self.body, link)[1])
            world = exact.matmul(vertices, _matrix(self.client, state[1]).T) + np.array(state[0])
            points.append(exact.matmul(world - tool_position, to_tool.T))
        return np.vstack(points)

    def blocked(self, positions: np.ndarray, approach: bool = False) -> str:
        """Why the arm at ``positions`` would be in the way (empty if it would not): the arm
        may touch neither table nor object, the hand not the table, nor the object when
        ``approach``; a held object goes with the hand. The idle arm, carried by the trunk
        (a lean turns and bends it), may touch neither: pressed onto the table it stick-slips,
        and a STOP after finds it moving."""
        hand = set(self.hand_links())
        idle = set(self.idle_links)
        links = [int(self.movable[i]) for i in self.arm] + self.idle_links
        for link, obstacle in sorted(self.kinematics.contacts(positions, links, CONTACT_MARGIN)):
            if obstacle == "object" and (self.holding() or (link in hand and not approach)):
                continue
            part = "the hand" if link in hand else "the idle arm" if link in idle else "the arm"
            return f"{part} would touch the {obstacle}"
        return ""

    def plan(self, steps: Sequence[Step]) -> list[JointMove]:
        """Joint moves that take the hand through ``steps`` in turn, each along a straight
        line (waypoints every centimetre, each solved from the one before).

        Planned from the commanded posture, before anything moves; raises ``Unreachable``
        when some point of the way is out of the arm's reach.
        """
        q = self.targets.copy()
        here = self.kinematics.tool_pose(q)
        self.kinematics.follow(self.world)
        moves = []
        for step in steps:
            count = max(1, math.ceil(exact.norm(step.target[0] - here[0]) / LINE_STEP))
            path = [q[self.arm]]
            for k in range(1, count + 1):
                point = (
                    here[0] + (step.target[0] - here[0]) * k / count,
                    np.array(self.client.getQuaternionSlerp(here[1], step.target[1], k / count)),
                )
                solution = self.kinematics.solve(point, q, position_tolerance=REACH_TOLERANCE / 2)
                if not solution.within(REACH_TOLERANCE, ORIENTATION_TOLERANCE):
                    where = ", ".join(f"{value:.2f}" for value in point[0])
                    raise Unreachable(
                        f"{step.description}: ({where}) is out of the arm's reach"
                        f" ({solution.position_error * 100:.1f} cm short)"
                    )
                blocked = self.blocked(solution.positions, step.approach)
                if blocked:
                    where = ", ".join(f"{value:.2f}" for value in point[0])
                    raise Unreachable(
                        f"{step.description}: at ({where}) {blocked}", "neighbour" in blocked
                    )
                q = solution.positions
                path.append(q[self.arm])
            here = step.target
            moves.append(
                JointMove(
                    step.description,
                    self.arm,
                    np.array(path),
                    step.speed or self.max_speed,
                    tool_target=step.target,
                    tolerance=step.tolerance,
                    until=step.until,
                )
            )
        return moves


def _matrix(client: Any, quaternion: Sequence[float]) -> np.ndarray:
    return np.array(client.getMatrixFromQuaternion(quaternion)).reshape(3, 3)
