"""PERCEIVE: the robot measures the object in front of it; it is never told its properties.

Two senses, both the robot's own:

- **The camera** (the embodiment's, :meth:`~sim.embodiment.Embodiment.camera_pose`: iCub's
  eyes in its head, the Panda's wrist camera) renders RGB, depth and segmentation. The
  object's pixels are back-projected to points in the world; the table's own pixels give the
  table's plane. The object's **size** is the height of its top above that plane (edge,
  diameter or height: the catalogue's ``size`` for all three shapes). Its **shape** comes
  from the top: the points within ``CAP_DEPTH`` of the highest form a flat face for a cube or
  a cylinder and a small cap for a sphere (``flatness``, the cap's area over the size
  squared), and that face is a square or a disc (``roundness``, 4 pi area / perimeter squared
  of its outline). Its **colour** is the mean colour of that top face, divided by the gain
  of the lamp above the table (the camera is calibrated to the lamp, not to the object).
- **Weighing by lifting**: the robot grasps and lifts the object (the GRASP program, with
  whatever hand the embodiment has), holds still and reads the arm's force-torque sensor
  (iCub's elbow, the Panda's wrist); it sets the object down, lifts the empty hand, holds still
  and reads again (the tare). The vertical difference of the two forces is its weight.

The outcome is achieved when every measurement was made: the object seen, lifted, still held
once weighed, and let go (where it went after, if not at rest on the table, the reason says).
What was measured goes into the action's ``measured`` values; :meth:`Features.from_measured`
reads them back.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from sim import exact
from sim.manipulation import grasp, release
from sim.motion import Motion, MotionResult
from sim.outcome import REST_SPEED, Outcome, Program, object_speed, table_check

if TYPE_CHECKING:
    from sim.embodiment import Embodiment
    from sim.world import World

Shape = Literal["cube", "sphere", "cylinder"]
SHAPES: tuple[Shape, ...] = ("cube", "sphere", "cylinder")

GRAVITY = 9.81
"""m/s^2, as the world sets it."""
IMAGE = (320, 240)
"""Width and height (pixels) of the robot's camera."""
FIELD_OF_VIEW = 60.0
"""Degrees, vertical."""
NEAR, FAR = 0.02, 3.0
"""m: the camera's clipping planes."""
LAMP = (0.0, 0.0, 1.0)
"""The direction of the lamp above the table (PyBullet's light direction)."""
LAMP_AMBIENT, LAMP_DIFFUSE = 0.6, 0.4
"""The lamp's ambient and diffuse coefficients: a face turned to it shows its colour times
their sum (the camera's gain, calibrated once for the lamp)."""
CAP_DEPTH = 0.04
"""The top face: object points within this fraction of the size below the highest point."""
FLAT = 0.45
"""A top face of area above this times the size squared is flat (cube, cylinder): a sphere's
cap is about 0.13, a cube's top 1, a cylinder's pi/4."""
ROUND = 0.9
"""A flat top whose outline has roundness above this is a disc (a cylinder): a square's is
pi/4 = 0.79, a disc's 1."""
MIN_PIXELS = 40
"""Fewer object pixels than this and the camera does not see the object well enough."""
WEIGH_TIME = 0.5
"""s the force sensor is averaged over, holding still."""
SETTLE = 0.5
"""s to hold still before a reading, so that the arm and the object stop swinging."""


@dataclass(frozen=True)
class Features:
    """What the robot perceived of an object (or, for comparison, what the catalogue says)."""

    mass: float
    """kg"""
    size: float
    """m: edge, diameter, or height of a cylinder (which is its diameter)."""
    colour: tuple[float, float, float]
    """RGB in [0, 1]."""
    shape: Shape

    @classmethod
    def from_measured(cls, measured: Mapping[str, float]) -> Features:
        """The features in the ``measured`` values of a PERCEIVE action.

        >>> Features.from_measured(
        ...     {"mass": 0.2, "size": 0.05, "red": 0.8, "green": 0.1, "blue": 0.1,
        ...      "flatness": 1.0, "roundness": 0.78})
        Features(mass=0.2, size=0.05, colour=(0.8, 0.1, 0.1), shape='cube')
        """
        return cls(
            mass=measured["mass"],
            size=measured["size"],
            colour=(measured["red"], measured["green"], measured["blue"]),
            shape=classify(measured["flatness"], measured["roundness"]),
        )

    def describe(self) -> str:
        """One line, as the outcome says it.

        >>> Features(0.21, 0.05, (0.8, 0.1, 0.1), "cube").describe()
        'mass 0.21 kg, colour (0.80, 0.10, 0.10), cube, 5.0 cm'
        """
        colour = ", ".join(f"{c:.2f}" for c in self.colour)
        return f"mass {self.mass:.2f} kg, colour ({colour}), {self.shape}, {self.size * 100:.1f} cm"

    def as_json(self) -> dict[str, object]:
        return {
            "mass": round(self.mass, 6),
            "size": round(self.size, 6),
            "colour": [round(c, 6) for c in self.colour],
            "shape": self.shape,
        }


def classify(flatness: float, roundness: float) -> Shape:
    """The shape whose top looks like this (see ``FLAT`` and ``ROUND``).

    >>> classify(0.13, 0.99), classify(1.0, 0.79), classify(0.8, 0.98)
    ('sphere', 'cube', 'cylinder')
    """
    if flatness < FLAT:
        return "sphere"
    return "cylinder" if roundness > ROUND else "cube"


@dataclass(frozen=True)
class Sighting:
    """What one look at the object gave: size, colour and the two shape descriptors."""

    size: float
    colour: tuple[float, float, float]
    flatness: float
    roundness: float
    pixels: int


def look(body: Embodiment) -> Sighting | str:
    """Look at the object with the robot's camera; a ``Sighting``, or why the camera could not
    measure it."""
    world = body.world
    assert world.object is not None
    if getattr(type(body), "camera_joint", None) is None:
        return f"{body.name} has no camera (its embodiment names no camera_joint)"
    rgb, points, segment = _capture(body)
    seen = segment == world.object
    table = segment == world.table
    pixels = int(seen.sum())
    if pixels < MIN_PIXELS:
        return f"the camera sees {pixels} pixels of the object (needs {MIN_PIXELS})"
    if not table.any():
        return "the camera does not see the table"
    plane = float(np.median(points[table][:, 2]))
    heights = points[seen][:, 2] - plane
    size = float(heights.max())
    cap = heights >= size * (1.0 - CAP_DEPTH)
    area, perimeter = _outline(points[seen][cap][:, :2])
    colour = rgb[seen][cap].mean(axis=0) / 255.0 / (LAMP_AMBIENT + LAMP_DIFFUSE)
    return Sighting(
        size=size,
        colour=(float(colour[0]), float(colour[1]), float(colour[2])),
        flatness=area / size**2,
        roundness=4 * np.pi * area / perimeter**2 if perimeter > 0 else 0.0,
        pixels=pixels,
    )


def _capture(body: Embodiment) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """RGB (h, w, 3), world points (h, w, 3) and segmentation (body ids, h, w) from the
    robot's camera."""
    client: Any = body.client
    width, height = IMAGE
    position, orientation = body.camera_pose()
    axes = np.array(client.getMatrixFromQuaternion(orientation)).reshape(3, 3)
    # The camera frame: z along the optical axis, x to the image's right, y down.
    view = client.computeViewMatrix(position, position + axes[:, 2], -axes[:, 1])
    projection = client.computeProjectionMatrixFOV(FIELD_OF_VIEW, width / height, NEAR, FAR)
    _, _, rgba, depth, segment = client.getCameraImage(
        width,
        height,
        view,
        projection,
        lightDirection=LAMP,
        lightAmbientCoeff=LAMP_AMBIENT,
        lightDiffuseCoeff=LAMP_DIFFUSE,
        lightSpecularCoeff=0.0,
        shadow=0,
        renderer=client.ER_TINY_RENDERER,
        flags=client.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX,
    )
    rgb = np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4))[..., :3]
    segment = np.reshape(np.asarray(segment, dtype=np.int64), (height, width))
    # The base of a body has link index -1: its pixels hold the body id alone.
    segment = np.where(segment >= 0, segment, -1)
    # Back-projection: normalised device coordinates through the inverse camera matrices.
    to_clip = exact.matmul(np.array(projection).reshape(4, 4).T, np.array(view).reshape(4, 4).T)
    u = (2.0 * (np.arange(width) + 0.5) / width) - 1.0
    v = 1.0 - (2.0 * (np.arange(height) + 0.5) / height)
    grid_u, grid_v = np.meshgrid(u, v)
    z = 2.0 * np.reshape(np.asarray(depth, dtype=np.float64), (height, width)) - 1.0
    clip = np.stack([grid_u, grid_v, z, np.ones_like(z)], axis=-1)
    world = exact.matmul(clip, exact.inverse(to_clip).T)
    return rgb, world[..., :3] / world[..., 3:], segment


def _outline(points: np.ndarray) -> tuple[float, float]:
    """Area and perimeter of the convex outline of (x, y) points (0, 0 for too few)."""
    from scipy.spatial import ConvexHull, QhullError

    if len(points) < 3:
        return 0.0, 0.0
    try:
        hull = ConvexHull(points)
    except QhullError:  # all on a line
        return 0.0, 0.0
    # For 2-d points, scipy's "volume" is the area and its "area" the perimeter.
    return float(hull.volume), float(hull.area)


class Weigh(Motion):
    """Hold still for ``SETTLE`` s, then average the force in the hand's sensor over
    ``WEIGH_TIME`` s (world frame, N): ``force`` once done."""

    def __init__(self, description: str, joint: int) -> None:
        self.description = description
        self.joint = joint
        self.samples: list[np.ndarray] = []

    @property
    def timeout(self) -> float:
        return SETTLE + WEIGH_TIME + 0.1

    def tick(self, body: Embodiment, elapsed: float) -> MotionResult | None:
        if elapsed >= SETTLE:
            self.samples.append(_sensor_force(body, self.joint))
        return MotionResult(True) if elapsed >= SETTLE + WEIGH_TIME else None

    @property
    def force(self) -> np.ndarray:
        return np.mean(self.samples, axis=0)


def _sensor_force(body: Embodiment, joint: int) -> np.ndarray:
    """The force the sensor in ``joint`` reads now, turned into the world frame."""
    client: Any = body.client
    reaction = np.array(client.getJointState(body.body, joint)[2][:3])
    orientation = client.getLinkState(body.body, joint, computeForwardKinematics=True)[5]
    rotation = np.array(client.getMatrixFromQuaternion(orientation)).reshape(3, 3)
    return exact.matmul(rotation, reaction)


def sensor_joint(body: Embodiment) -> int:
    """The joint of the force sensor: the embodiment's ``force_sensor_joint``, else the joint
    where the hand meets the arm (the hand link whose parent is not part of the hand).
    Everything the hand holds weighs on it."""
    if body.force_sensor_joint is not None:
        return int(body.movable[body.index[body.force_sensor_joint]])
    hand = set(body.hand_links())
    roots = [
        link for link in sorted(hand) if body.client.getJointInfo(body.body, link)[16] not in hand
    ]
    assert len(roots) == 1, f"the hand of {body.name} hangs from {len(roots)} joints"
    return roots[0]


def perceive(body: Embodiment) -> Program:
    """Look at the object, then weigh it by lifting: every property must be measured."""
    world = body.world
    if world.object is None:
        return Outcome(False, "perceive: there is no object in the scene")
    sighting = look(body)
    if isinstance(sighting, str):
        return Outcome(False, f"perceive: {sighting}")
    measured = {
        "size": sighting.size,
        "red": sighting.colour[0],
        "green": sighting.colour[1],
        "blue": sighting.colour[2],
        "flatness": sighting.flatness,
        "roundness": sighting.roundness,
    }
    # The hand chooses its grasp by what the camera saw, not by what the scene says.
    body.seen = (classify(sighting.flatness, sighting.roundness), sighting.size)
    joint = sensor_joint(body)
    body.client.enableJointForceTorqueSensor(body.body, joint, True)
    lifted = yield from grasp(body)
    if not lifted.achieved:
        return Outcome(False, f"perceive: cannot lift the object to weigh it: {lifted.reason}")
    loaded = Weigh("weigh the object held up", joint)
    yield loaded
    if not body.holding():
        return Outcome(
            False,
            "perceive: the object slipped from the hand while it was weighed: "
            + body.hand_contacts(),
        )
    # RELEASE sets the object down and lifts the open hand clear of it: the tare. An object
    # that then rolls away was weighed all the same; the reason says where it went.
    put_down = yield from release(body)
    if body.holding():
        return Outcome(False, f"perceive: cannot let go of the object: {put_down.reason}")
    note = "" if put_down.achieved else f" (then {put_down.reason})"
    empty = Weigh("weigh the empty hand (tare)", joint)
    yield empty
    # The weight is what the object adds along the vertical: a push of the object against the
    # forearm (outside the hand) adds horizontal force at the sensor, not weight.
    measured["mass"] = max(0.0, float(loaded.force[2] - empty.force[2])) / GRAVITY
    features = Features.from_measured(measured)
    return Outcome(True, f"measured {features.describe()}{note}", measured)


def put_back(world: World, start: tuple[float, float]) -> str | None:
    """After PERCEIVE, before the next word: if the object is no longer at rest on the table
    (a ball rolled away from where it was set down, or off the table), the experimenter puts
    it back at ``start``, at rest, as it was shown, and this says so; None if it stays where
    the robot set it down. At rest on the table is what the object outcomes judge
    (:func:`sim.outcome.table_check`, ``REST_SPEED``)."""
    if world.object is None:
        return None
    off_table, speed = table_check(world), object_speed(world)
    if off_table is None and speed < REST_SPEED:
        return None
    x, y, z = world.object_position()
    moving = f"on the table, still moving at {speed:.3f} m/s"
    where = moving if off_table is None else "off the table"
    spec = world.target
    assert spec is not None
    client: Any = world.client
    height = world.support + spec.extents[2] / 2
    client.resetBasePositionAndOrientation(world.object, (*start, height), (0, 0, 0, 1))
    client.resetBaseVelocity(world.object, (0, 0, 0), (0, 0, 0))
    return (
        f"the object was {where} at ({x:.2f}, {y:.2f}, {z:.2f}) after PERCEIVE; the experimenter"
        f" put it back where it was shown, at ({start[0]:.2f}, {start[1]:.2f})"
    )
