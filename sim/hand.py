"""iCub's fingered right hand: hand sequences in joint space, and what its contacts measure.

The hand is ``left_hand_mk3`` of ``icub-models`` mirrored onto the right arm
(:func:`sim.assets.graft_hand`): 11 joints (thumb opposition, rotation and two flexions, index
adduction, two flexions each of index, middle and little finger). As in iCub's
actionPrimitives, the hand moves through named poses in joint space (``open``, the grasp
pre-shape, ``close``), each joint at a bounded speed and torque; a pose is done when every
joint is at its target, or still because the object blocks it. Nothing here sets a flag: what
the hand did is read back from its measured joints and contacts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from sim.motion import SETTLED_SPEED, Instant, JointMove, Motion, MotionResult

if TYPE_CHECKING:
    from sim.embodiment import Embodiment

HANDS = ("fingers", "magnet")
"""How iCub's hand holds an object: by its fingers (contact and friction, the default), or by a
constraint fixing a touched object to the palm (the magnet: an explicit option, never the
default, named in every episode that uses it)."""

FINGER_SPEED = 3.0
"""rad/s: the peak speed of the finger joints in a hand sequence."""

FINGER_TORQUE = 0.6
"""N·m: the most a finger or thumb joint's motor exerts (iCub's fingers are tendon-driven and
weak: a few newtons at the fingertip)."""

FINGER_FRICTION = 1.5
"""Lateral friction of the fingers and palm (iCub's fingertips are silicone skin, 1 to 2 on
wood or plastic); PyBullet multiplies it by the object's own, so a frictionless object slips
whatever the grip. With 1.0 the fingertips of a cube held through STOP sat at the friction
cone's edge and the cube squeezed out between thumb and fingers (docs/robot.md)."""

HELD_TORQUE = 2.0
"""N·m a joint the settled grip holds where it stopped resists with (:meth:`Hand.settle`): the
hand's gearboxes are not back-drivable, so the squeeze of the fingers does not push the thumb's
rotation or the index's adduction aside (at their 0.6 N·m bound it did, and the held cube
squeezed out)."""

ARMATURE = 1e-4
"""kg·m²: the inertia each finger link is given about its joint, standing for the reflected
inertia of its motor and gearbox (the links alone, a few grams, have ~1e-6 kg·m², too little
for a stable contact at a 240 Hz step)."""

FINGER_DAMPING = 0.01
"""N·m·s/rad: the finger joints' viscous damping. The model's 1.0 damps faster than a physics
step can follow and PyBullet's explicit damping diverges; none at all lets the position motors
chatter at ~0.4 rad/s about their targets; this takes ~40 % of a joint's speed off per step."""

GRIP_PRELOAD = 0.1
"""rad: once the hand has closed, each joint the object stopped short of its target holds this
far past where it stopped (:meth:`Hand.settle`): its motor, still bounded by its torque, keeps
pressing on the object, and follows it that far if it slips. With 0.03 the diagonal grasp let
a slipping 0.43 kg cube go as the hand lifted it; the wrap, which cages the object, holds
with less (:data:`sim.preshape.WRAP_PRELOAD`)."""

ROLLING_SHAPES = ("sphere",)
"""The objects that roll on the table, which get no friction anchor of their own
(:meth:`Hand.prepare_object`)."""

AT_POSE = 0.08
"""rad: a finger joint this close to its pose's target counts as there."""

GRAVITY = 9.81

THUMB = "thumb"
FINGERS = ("index", "medium", "pinky")

POSES: dict[str, dict[str, float]] = {
    # Fingers straight, thumb opposed under the palm but clear of it: the hand open. No
    # joint at a limit of its range, where its motor would push against the limit.
    "open": {
        "metacarpus": 0.85, "thumb_rotation": -1.1, "thumb_proximal": 0.1,
        "thumb_distal": 0.1, "index_adduction": 0.05,
        "index_proximal": 0.05, "index_distal": 0.05, "medium_proximal": 0.05,
        "medium_distal": 0.05, "pinky_proximal": 0.05, "pinky_distal": 0.05,
    },
    # Open, the thumb beside the index in the palm's plane instead of opposed under it: the
    # hand that comes down over a cube or can (sim.preshape's diagonal grasp). Its lowest point
    # is 3.3 cm under the palm instead of 7, so that the arm reaches above an object close to
    # the body (after PULL).
    "approach": {
        "metacarpus": 0.05, "thumb_rotation": -1.1, "thumb_proximal": 0.1,
        "thumb_distal": 0.1, "index_adduction": 0.05,
        "index_proximal": 0.05, "index_distal": 0.05, "medium_proximal": 0.05,
        "medium_distal": 0.05, "pinky_proximal": 0.05, "pinky_distal": 0.05,
    },
    # Everything flexed: around an object, the fingers and thumb stop on it and squeeze.
    "close": {
        "metacarpus": 0.85, "thumb_rotation": -1.1, "thumb_proximal": 1.3,
        "thumb_distal": 0.8, "index_adduction": 0.05,
        "index_proximal": 1.6, "index_distal": 1.6, "medium_proximal": 1.6,
        "medium_distal": 1.6, "pinky_proximal": 1.6, "pinky_distal": 1.6,
    },
}  # fmt: skip
"""The hand sequences' poses (rad), by joint without the ``r_hand_`` prefix and ``_joint``."""


def joint_name(short: str) -> str:
    """The URDF name of hand joint ``short``.

    >>> joint_name("index_proximal")
    'r_hand_index_proximal_joint'
    """
    return f"r_hand_{short}_joint"


@dataclass(frozen=True)
class Grip:
    """The hand's contacts with the object now: which digits touch it, how hard, and whether
    thumb and a finger press on opposing sides."""

    thumb: bool
    fingers: tuple[str, ...]
    opposed: bool
    normal_force: float
    """N: the sum of the contact normal forces of the hand on the object."""
    load: float
    """N: the upward force the hand exerts on the object (normal and friction forces summed):
    its weight, when it hangs still in the hand."""

    @property
    def holds(self) -> bool:
        """Thumb and at least one finger on opposing sides of the object."""
        return self.thumb and bool(self.fingers) and self.opposed

    def describe(self) -> str:
        """What touches, in words."""
        digits = ([THUMB] if self.thumb else []) + list(self.fingers)
        if not digits:
            return "no finger touches the object"
        verb = "touches" if len(digits) == 1 else "touch"
        sides = (
            ""
            if len(digits) == 1
            else (" on opposing sides" if self.opposed else " not on opposing sides")
        )
        return f"{', '.join(digits)} {verb} it{sides} ({self.normal_force:.1f} N)"


class Hand:
    """The fingered hand of ``body``: its joints (indices into the body's movable joints) and
    links, by digit."""

    def __init__(self, body: Embodiment) -> None:
        self.body = body
        self.client: Any = body.client
        self.joints = np.array([body.index[joint_name(short)] for short in POSES["open"]])
        self.held = np.zeros(len(self.joints), dtype=bool)
        """Which joints the settled grip holds where they stopped, at ``HELD_TORQUE``."""
        self.links: dict[str, list[int]] = {digit: [] for digit in (THUMB, *FINGERS)}
        for name, joint in zip(body.names, body.movable, strict=True):
            for digit in self.links:
                if name.startswith(f"r_hand_{digit}") or (
                    digit == THUMB and name == joint_name("metacarpus")
                ):
                    self.links[digit].append(int(joint))
        self._digit_of = {link: digit for digit, links in self.links.items() for link in links}
        for link in self.all_links():
            # No joint-speed clamp: PyBullet cuts a clamped joint's speed without a reaction
            # force, momentum the arm's force sensor never sees (a held ball trembling in the
            # fingers was weighed up to 13 % light).
            self.client.changeDynamics(body.body, link, localInertiaDiagonal=(ARMATURE,) * 3)
            # A call of its own: given with the inertia, it does not take effect (PyBullet 3.2).
            self.client.changeDynamics(body.body, link, jointDamping=FINGER_DAMPING)
        # Friction anchors: each contact's friction also corrects the drift of its contact point,
        # so a squeezed object sticks. Without them the fingers pressing on the object slip and
        # catch again every few steps and chatter at up to 6 rad/s (with: below 0.001 rad/s).
        # A contact is anchored when either body is: every contact of the hand with the object.
        for link in (*self.all_links(), *self.palm_links()):
            self.client.changeDynamics(
                body.body, link, lateralFriction=FINGER_FRICTION, frictionAnchor=1
            )
        self.prepare_object()

    def prepare_object(self) -> None:
        """Give the world's object (if any) its friction anchor too (call for a new object),
        unless it rolls (:data:`ROLLING_SHAPES`).

        The object's own anchor adds only its contacts with the table and the floor (the
        hand's are anchored by the hand). An anchor pins where a contact's friction acts, and
        a rolling contact's point must move: a ball rolling on an anchored table at 2 cm/s was
        pulled back toward where it touched first and rolled on for seconds (with no rolling
        friction it sped up, to 15 cm/s), where an unanchored one stops within 0.5 s. Balls
        released on the table rolled on and failed RELEASE's "at rest" check.
        """
        world = self.body.world
        if world.object is None or world.target is None:
            return
        if world.target.shape not in ROLLING_SHAPES:
            self.client.changeDynamics(world.object, -1, frictionAnchor=1)

    def palm_links(self) -> tuple[int, ...]:
        """The palm (the link the fingers hang from)."""
        return (int(self.body.movable[self.body.index["r_wrist_yaw"]]),)

    def all_links(self) -> tuple[int, ...]:
        """Every finger and thumb link."""
        return tuple(link for links in self.links.values() for link in links)

    def targets(self, pose: str | Mapping[str, float]) -> np.ndarray:
        """The joint targets of ``pose`` (a name of ``POSES``, or targets by joint as there),
        in the order of ``joints``."""
        targets = POSES[pose] if isinstance(pose, str) else pose
        return np.array([targets[short] for short in POSES["open"]])

    def sequence(self, pose: str | Mapping[str, float], description: str) -> list[Motion]:
        """The motion that takes the fingers to ``pose`` at ``FINGER_SPEED``."""
        return [HandMove(description, self.joints, self.targets(pose))]

    def closing(
        self, poses: Sequence[tuple[str, Mapping[str, float]]], preload: float = GRIP_PRELOAD
    ) -> list[Motion]:
        """The hand sequence through ``poses`` ((description, pose) in turn), then the grip
        settled where the fingers stopped with ``preload`` (rad, :meth:`settle`)."""
        moves = [HandMove(description, self.joints, self.targets(pose))
                 for description, pose in poses]  # fmt: skip

        def settle() -> None:
            self.settle(moves[0].path[0], moves[-1].goal, preload)  # path[0]: where it began

        return [*moves, Instant("settle the grip", settle)]

    def settle(self, start: np.ndarray, goal: np.ndarray, preload: float) -> None:
        """Hold the grip the hand closed into from ``start`` toward ``goal`` (joint targets):
        each joint that stopped short of its goal, on the object, holds ``preload`` (rad) past
        where it stopped; every other joint holds where it is.

        Left with the closing pose as targets, every joint the object blocked kept its motor
        at full torque against it, and so did a joint the object pushed past its target (the
        wrap's thumb wall, pushed onto its joint limit): where a finger or the thumb was wedged
        between the object and a joint limit, contact, limit and saturated motor fought every
        step, and the joint trembled at up to 7 rad/s in the still hand. The preload is how far
        a joint may still follow the object (:data:`GRIP_PRELOAD`).
        """
        measured = self.body.joint_positions()[self.joints]
        direction = np.sign(goal - start)
        short = (np.sign(goal - measured) == direction) & (direction != 0)
        push = np.clip(goal - measured, -preload, preload)
        self.body.targets[self.joints] = np.where(short, measured + push, measured)
        self.held = ~short
        self.body.forces[self.joints[self.held]] = HELD_TORQUE

    def free(self) -> None:
        """Every hand joint back to its full torque, none held (before the hand moves again)."""
        self.held = np.zeros(len(self.joints), dtype=bool)
        self.body.forces[self.joints] = FINGER_TORQUE

    def error(self, pose: str) -> np.ndarray:
        """Measured minus target position of each hand joint (rad) for ``pose``."""
        return self.body.joint_positions()[self.joints] - self.targets(pose)

    def at(self, pose: str) -> bool:
        """Whether every hand joint is within ``AT_POSE`` of ``pose`` (measured)."""
        return bool(np.abs(self.error(pose)).max() <= AT_POSE)

    def grip(self, weigh: bool = True) -> Grip:
        """The hand's contacts with the object, measured now; without ``weigh`` its ``load``
        is not measured (0: what the hold watch asks at every step needs none)."""
        world = self.body.world
        if world.object is None:
            return Grip(False, (), False, 0.0, 0.0)
        # Sums of the contact normals and their counts, by digit, in plain floats: the hold
        # watch asks this after every physics step.
        sums: dict[str, list[float]] = {}
        pressing = 0.0
        for point in self.client.getContactPoints(self.body.body, world.object):
            pressing += point[9]
            digit = self._digit_of.get(point[3])
            if digit is not None and point[9] > 0.0:
                # contactNormalOnB: from the object's surface toward the digit.
                total = sums.setdefault(digit, [0.0, 0.0, 0.0, 0.0])
                normal = point[7]
                total[0] += normal[0]
                total[1] += normal[1]
                total[2] += normal[2]
                total[3] += 1.0
        thumb = THUMB in sums
        fingers = tuple(digit for digit in FINGERS if digit in sums)
        opposed = False
        if thumb and fingers:
            t = sums[THUMB]
            opposed = any(
                (t[0] * f[0] + t[1] * f[1] + t[2] * f[2]) / (t[3] * f[3]) < -0.3
                for f in (sums[digit] for digit in fingers)
            )
        return Grip(thumb, fingers, opposed, pressing, self.body.hand_load() if weigh else 0.0)


class HandMove(JointMove):
    """A hand sequence's move to ``goal``: like iCub's hand motion, done once every joint is at
    its target or blocked (still short of it, on the object); whether that is the pose asked
    for is the program's outcome to check, from the measured joints and contacts.

    The move starts from the joints' targets as it begins, not as it was made: a sequence of
    several moves, made at once, goes from each pose to the next (made from the targets before
    the first ran, the second went back to where the first began, and a thumb swung into
    opposition swung out again as the fingers closed)."""

    def __init__(self, description: str, joints: np.ndarray, goal: np.ndarray) -> None:
        super().__init__(description, joints, np.array([goal]), FINGER_SPEED)
        self.goal = goal
        self.started = False

    def tick(self, body: Embodiment, elapsed: float) -> MotionResult | None:
        if not self.started:
            self.started = True
            self.follow(np.array([body.targets[self.joints], self.goal]))
        body.targets[self.joints] = self.reference(elapsed)
        if elapsed < self.duration:
            return None
        speeds = np.abs(body.joint_velocities()[self.joints])
        return MotionResult(True) if speeds.max() < SETTLED_SPEED else None

    def timed_out(self, body: Embodiment) -> MotionResult:
        # Fingers squeezing an object may tremble: the move is over all the same.
        return MotionResult(True)
