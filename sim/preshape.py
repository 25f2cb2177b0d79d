"""How iCub's fingered hand takes hold of an object: a grasp chosen from the object's shape and
size, as iCub's actionPrimitives picks a hand sequence for what it is to grasp.

The hand (:mod:`sim.hand`) closes its fingers toward the wrist and its thumb across the palm:
thumb and fingers meet at right angles, not head on. Three grasps work with that:

- **diagonal** (cubes and cylinders larger than ``SMALL``): the open hand comes down until the
  palm touches the object's top. Over a cube the thumb lies beside the index in the palm's
  plane as it comes down (``approach`` in :data:`sim.hand.POSES`: the hand's lowest point
  3.3 cm under the palm instead of 7, so that the arm reaches above a cube near the body),
  swings into opposition beside it, then everything closes and the fingers hold with
  ``DIAGONAL_SQUEEZE``; over a can everything closes at once at full torque. A cube is turned by
  ``OPPOSITION`` from the hand, so that thumb and fingers press on two opposite faces; a
  cylinder's flat base keeps it standing while the fingers push it onto the thumb.
- **wrap** (every sphere, and any object of ``SMALL`` or less): the hand comes down with its
  thumb already under the palm as a wall (``THUMB_WALL``; for a cube its tip flexed to the
  limit, ``CUBE_WALL_DISTAL``, so that the cube's face cannot bend it), the object's near
  side just clear of it, until any part of the hand touches the object; the fingers bend
  their tips down beyond the object (``HOOK``: a finger curling whole from straight would hit
  the table first), then curl and push the object onto the thumb: thumb and fingers on
  opposite sides of it (a ball's contact normals run through its centre, so only such a grip
  holds it). A cube faces the hand square (thumb and fingers on two opposite faces).
- **power** (a ball too big to hook beyond, over ``HOOK_REACH``): the open hand comes down
  until it touches the ball, the thumb swings under the palm, and the fingers curl whole
  around the ball's far side, pushing it onto the thumb.

Letting go of a wrapped object, only the fingers open: the thumb stays under the palm until
the hand is shaped for the next grasp (swung out fast beside a ball resting on the table, it
flicked the ball off the table).

Near ``SMALL`` neither grasp is sure of a cube or can: if one leaves the object on the table
(the hand closed beside it, or lifted without it), GRASP tries the other, then the first again
from where the object now lies (:func:`grasps`), as a robot feels the object not come up with
its hand and takes hold again; each try is judged as strictly as one alone.

All hold by friction alone, each finger motor at its bounded torque
(:data:`sim.hand.FINGER_TORQUE`): a frictionless or a too heavy object slips out as the hand
lifts, and GRASP says so.

What the grasp is chosen from is the object as the robot knows it: what its camera measured
when PERCEIVE looked (:attr:`sim.embodiment.Embodiment.seen`), otherwise the scene's object
(the programs of a word are told the scene, as before).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sim.hand import FINGERS, GRIP_PRELOAD, POSES

if TYPE_CHECKING:
    from sim.embodiment import Embodiment

SMALL = 0.048
"""m: a cube or cylinder this size or less is wrapped like a ball (the diagonal grasp's fingers
close past it: of the randomised scenes' cubes, those of 4.5 to 4.8 cm were closed on with the
thumb not opposite, 6 GRASPs of 100)."""

OPPOSITION = np.pi / 4
"""rad: the diagonal grasp turns the hand by this from a cube's face. The thumb presses across
the palm and the fingers bend toward the wrist, so thumb and fingers oppose along the palm's
diagonal: the hand turned by this from a face squeezes the cube across two opposite faces."""

DIAGONAL_POINT = (0.025, -0.005)
"""m: where the object's centre goes in the palm frame for the diagonal grasp: under the palm,
between the thumb's base and the bent fingers, toward the thumb."""

THUMB_WALL: Mapping[str, float] = {
    "metacarpus": 1.2, "thumb_rotation": 0.0, "thumb_proximal": 1.3, "thumb_distal": 0.8,
}  # fmt: skip
"""The thumb's joints (rad) as a wall under the palm: its tip about 1.4 cm along the palm
frame's x from the origin and 2.5 cm below the palm."""

CUBE_WALL_DISTAL = 0.96
"""rad: the thumb wall's distal flexion when the wrap takes a cube: the joint's limit. The
fingers push the cube's flat face onto the thumb's tip and flex its distal joint from 0.8 onto
the limit as they curl; held there by the object, contact and limit fought at about 70 Hz, and
the joint trembled at 0.05-0.15 rad/s through STOP; yielding as the fingers curled, the wall let
the cube turn out of the wrap, and the hand lifted without it. Set there from the start, the
wall stands (of the 25 randomised cubes of 4.3-4.8 cm, the wrap's first try holds 22, 15
before; KEEP on the 45 wrapped cubes of seeds 0-99: STOP's trembles 6 -> 2). A ball, whose contact
pushes through its centre, leaves the distal joint short of its limit: its wall stays at 0.8
(at the limit, 6 of 40 catalogue balls trembled through STOP, 1 at 0.8); cans were not
measured."""

HOOK = 0.2
"""rad: the fingers' proximal flexion while their distal joints bend (the hook): the finger
tips come down beyond the object, clear of the table, before the fingers curl it in."""

HOOK_DISTAL = 1.0
"""rad: the fingers' distal flexion in the hook: bent less than fully, the tips come down
further out, beyond even the smallest ball's far side."""

WRAP_X = 0.034
"""m: the palm frame's x of the wrapped object's centre, less its radius: its near side clear
of the thumb wall as the hand comes down (the descent drifts by up to 1 cm toward the thumb;
with less room the smallest balls met the thumb on the way down and were pushed out)."""

WRAP_Y = -0.02
"""m: the palm frame's y of the wrapped object's centre: in line with the thumb wall, under the
index and middle fingers."""

HOOK_REACH = 0.062
"""m: the palm frame's x of the hooked finger tips; an object whose centre would go further out
is too big to hook beyond, and the hand takes it by the power grasp."""

SQUEEZE = 0.3
"""N·m: the fingers' torque once they have curled around a wrapped or power-grasped object, half
the thumb's: pressed by the full torque of three fingers, the thumb wall's motors are at their
limit, and their position servos slip and catch at up to 5 rad/s (the object held, but
trembling in the hand and on the force sensor)."""

DIAGONAL_SQUEEZE = 0.4
"""N·m: the fingers' torque once the diagonal grasp has closed: with their full torque on a cube,
a fingertip slipped and caught at up to 4 rad/s while the cube hung still in the hand (STOP);
with ``SQUEEZE`` the 0.43 kg block slipped 1 cm down as the hand lifted it."""

WRAP_PRELOAD = 0.03
"""rad: the preload the wrap and power grasps settle their grip with (:meth:`sim.hand.Hand.settle`):
with the diagonal grasp's 0.1 rad, a ball held in the wrap still trembled through STOP for 12 of
40 catalogue balls, with this for none."""

REGRASP_BAND = 0.006
"""m: a cube or can this close to ``SMALL`` has other tries (:func:`grasps`): the grasp of the
other side of ``SMALL``, then its own again. Of the 25 randomised scenes' cubes of 4.3 to
4.8 cm (seeds 0-99), the wrap holds 22 at the first try (10 stayed on the table as the hand
lifted before its thumb wall was set at the limit, :data:`CUBE_WALL_DISTAL`), the diagonal
grasp 17; tried in turn, 24."""

POWER_POINT = (0.036, -0.02)
"""m: where the centre of an object taken by the power grasp goes in the palm frame."""


@dataclass(frozen=True)
class Grasp:
    """One way of taking hold: its name, the hand's pose as it comes down (the pre-shape) and
    when it lets go (``opened``), where the object's centre goes in the palm frame, the hand's
    yaw from a cube's face, whether the descent stops at the palm's touch (else at any touch),
    the hand sequence that closes it ((description, pose) in turn), and the fingers' torque once
    closed."""

    name: str
    preshape: Mapping[str, float]
    opened: Mapping[str, float]
    point: tuple[float, float]
    cube_yaw: float
    palm_stop: bool
    closing: tuple[tuple[str, Mapping[str, float]], ...]
    squeeze: float | None = None
    """N·m the fingers (not the thumb) hold with once closed; None: their full torque."""
    preload: float = GRIP_PRELOAD
    """rad past where they stopped the joints hold once closed (:meth:`sim.hand.Hand.settle`)."""


def known_object(body: Embodiment) -> tuple[str, float] | None:
    """The object's shape and size as the robot knows them: as its camera measured them, if it
    looked, otherwise as the scene gives them (a box as the cube of its narrower side); None
    without an object."""
    if body.seen is not None:
        return body.seen
    spec = body.world.target
    if spec is None:
        return None
    return ("cube" if spec.shape == "box" else spec.shape, spec.width)


def choose(shape: str, size: float) -> Grasp:
    """The grasp for an object of ``shape`` and ``size`` (m).

    >>> objects = [("cube", 0.05), ("cube", 0.04), ("sphere", 0.05), ("sphere", 0.068)]
    >>> [choose(shape, size).name for shape, size in objects]
    ['diagonal', 'wrap', 'wrap', 'power']
    """
    return _diagonal(shape) if shape != "sphere" and size > SMALL else _enclosing(shape, size)


def grasps(shape: str, size: float) -> tuple[Grasp, ...]:
    """The grasps to try, in turn, on an object of ``shape`` and ``size`` (m) (GRASP tries the
    next when one leaves the object on the table): the one :func:`choose` picks; for a cube or
    can within ``REGRASP_BAND`` of ``SMALL`` then the one of the other side of ``SMALL``, then
    the first again, from where the object now lies.

    >>> objects = [("cube", 0.046), ("cube", 0.05), ("cube", 0.03), ("sphere", 0.046)]
    >>> [[grasp.name for grasp in grasps(shape, size)] for shape, size in objects]
    [['wrap', 'diagonal', 'wrap'], ['diagonal', 'wrap', 'diagonal'], ['wrap'], ['wrap']]
    """
    first = choose(shape, size)
    if shape == "sphere" or abs(size - SMALL) > REGRASP_BAND:
        return (first,)
    other = _enclosing(shape, size) if first.name == "diagonal" else _diagonal(shape)
    return (first, other, first)


def _diagonal(shape: str) -> Grasp:
    """The diagonal grasp of a cube or (``shape`` not a cube) a can."""
    if shape != "cube":  # a can: the open hand closes at once, at full torque
        return Grasp("diagonal", POSES["open"], POSES["open"], DIAGONAL_POINT, OPPOSITION,
                     True, (("close the hand", POSES["close"]),))  # fmt: skip
    closing = (("oppose the thumb", POSES["open"]), ("close the hand", POSES["close"]))
    return Grasp("diagonal", POSES["approach"], POSES["open"], DIAGONAL_POINT, OPPOSITION,
                 True, closing, DIAGONAL_SQUEEZE)  # fmt: skip


def _enclosing(shape: str, size: float) -> Grasp:
    """The wrap of an object of ``shape`` and ``size`` (m), or the power grasp if it is too big
    to hook beyond."""
    thumb = {**THUMB_WALL, **({"thumb_distal": CUBE_WALL_DISTAL} if shape == "cube" else {})}
    wall = {**POSES["open"], **thumb}
    flexed = {**POSES["close"], **thumb}
    if WRAP_X + size / 2 > HOOK_REACH:
        return Grasp(
            "power",
            POSES["open"],
            POSES["open"],
            POWER_POINT,
            0.0,
            False,
            (("set the thumb under the palm", wall), ("curl the fingers around it", flexed)),
            SQUEEZE,
            WRAP_PRELOAD,
        )
    hook = {**flexed, **{f"{finger}_proximal": HOOK for finger in FINGERS},
            **{f"{finger}_distal": HOOK_DISTAL for finger in FINGERS}}  # fmt: skip
    return Grasp(
        "wrap",
        wall,
        wall,
        (WRAP_X + size / 2, WRAP_Y),
        0.0,
        False,
        (("hook the fingers beyond the object", hook), ("curl the fingers around it", flexed)),
        SQUEEZE,
        WRAP_PRELOAD,
    )


def grasp_for(body: Embodiment) -> Grasp:
    """The grasp GRASP uses now on the object in front of ``body``: the first of
    :func:`grasps`, or the next after one failed (:attr:`~sim.embodiment.Embodiment.grasp_attempt`);
    the diagonal grasp without an object."""
    known = known_object(body)
    options = grasps(*known) if known is not None else (choose("cube", 1.0),)
    return options[min(body.grasp_attempt, len(options) - 1)]
