"""The motor programs, each a small program of arm, hand and face commands with an
explicit physical outcome, registered by name.

A program is a generator: it yields motions, the action queue runs each on the physics and
sends back how it ended, and the program returns an :class:`~sim.outcome.Outcome` measured
on the world. Every program starts from whatever state the one before left (object held or
not, arm anywhere) and either achieves its outcome or says why not.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from sim import exact
from sim.embodiment import Embodiment, Step, Unreachable
from sim.face import EXPRESSIONS
from sim.manipulation import grasp, pull, push, raise_hand, release
from sim.motion import STILL_SPEED, STILL_WINDOW, Hold, Instant
from sim.names import MOTOR_PROGRAM_NAMES
from sim.outcome import Outcome, Program, perform
from sim.perception import perceive

HOLD_TIME = 1.0
"""s STOP keeps the posture."""
FACE_TIME = 0.5
"""s a face program keeps the expression on before the next action (the LEDs switch at once)."""
MIN_FACE_PIXELS = 40
"""Pixels of the expression the viewer's eye must see (of about 150 when face to face)."""
FACING_TOLERANCE = np.radians(20.0)
"""rad: the face must point at most this far from the viewer's eyes."""
HAND_TOLERANCE = 0.01
"""m within which MOVE_ARM_AWAY and MOVE_ARM_TOWARD must bring the hand."""


def stop(body: Embodiment) -> Program:
    """Hold the posture for HOLD_TIME: every joint must stay still, measured on its position
    over windows of :data:`~sim.motion.STILL_WINDOW` (a joint resting on its limit is still);
    that the held object stays held is the hold watch's to judge (:mod:`sim.hold`)."""
    start = body.tool_pose()[0]
    hold = Hold("hold the posture", HOLD_TIME)
    yield hold
    drift = exact.norm(body.tool_pose()[0] - start)
    measured = {"peak_joint_speed": hold.peak_speed, "hand_drift": drift}
    if hold.peak_speed >= STILL_SPEED:
        joint = body.names[hold.peak_joint]
        holding = " while holding the object" if body.holding() else ""
        return Outcome(
            False,
            f"stop: {joint} moved at {hold.peak_speed:.3f} rad/s{holding}"
            f" (still is below {STILL_SPEED:g} rad/s over {STILL_WINDOW:g} s)",
            measured,
        )
    return Outcome(
        True,
        f"held still for {HOLD_TIME:g} s (peak joint speed {hold.peak_speed:.4f} rad/s)",
        measured,
    )


def _expression(name: str) -> Callable[[Embodiment], Program]:
    code = EXPRESSIONS[name]

    def program(body: Embodiment) -> Program:
        viewer = body.world.scene.viewer
        try:
            turn, off = body.gaze.face(viewer, "turn the head to the viewer", body.holding())
        except Unreachable as error:
            return Outcome(False, f"{name}: {error}")
        if off > FACING_TOLERANCE:
            where = ", ".join(f"{value:.2f}" for value in viewer)
            return Outcome(
                False,
                f"{name}: the viewer at ({where}) is outside the head's range: turned as far as"
                f" neck and trunk go, the face would point {np.degrees(off):.0f} degrees away"
                f" (at most {np.degrees(FACING_TOLERANCE):.0f})",
                {"gaze_error": off},
            )
        try:
            body.gaze.check_clear(turn)
        except Unreachable as error:
            return Outcome(False, f"{name}: {error}", {"gaze_error": off})
        failure = yield from perform(turn)
        yield Instant(f"show {code}", lambda: body.face.show(name))
        yield Hold(f"keep showing {code}", FACE_TIME)
        return _face_outcome(body, name, failure)

    program.__name__ = name
    program.__doc__ = (
        f"Turn the face to the viewer and show the {name} expression (iCub's emotion code"
        f" {code!r}): the viewer's eye must see it, and no other, with the face turned to them."
    )
    return program


_SHOWN = {code: f"the {name} ({code})" for name, code in EXPRESSIONS.items()}
"""How an outcome names each expression iCub shows: "the smile (hap)"."""


def _face_outcome(body: Embodiment, name: str, failure: str | None) -> Outcome:
    """Whether the viewer sees the expression ``name`` (a motor program's), and no other, with
    the face turned to them; each said by its name and iCub's code: "the smile (hap)"."""
    code = EXPRESSIONS[name]
    viewer = body.world.scene.viewer
    seen = body.face.seen_from(body.world, viewer)
    off = body.gaze.error(viewer)
    measured = {"face_pixels": float(seen[code]), "gaze_error": off}
    degrees = f"{np.degrees(off):.0f} degrees"
    if failure:
        return Outcome(False, failure, measured)
    others = [other for other, count in seen.items() if other != code and count]
    if seen[code] < MIN_FACE_PIXELS:
        return Outcome(
            False,
            f"the viewer sees {seen[code]} pixels of {_SHOWN[code]} (needs {MIN_FACE_PIXELS});"
            f" the face points {degrees} away from them",
            measured,
        )
    if others:
        besides = " and ".join(_SHOWN[other] for other in others)
        return Outcome(False, f"the viewer sees {besides} besides {_SHOWN[code]}", measured)
    if off > FACING_TOLERANCE:
        return Outcome(
            False,
            f"the face points {degrees} away from the viewer"
            f" (at most {np.degrees(FACING_TOLERANCE):.0f})",
            measured,
        )
    return Outcome(
        True,
        f"the viewer sees {_SHOWN[code]}: {seen[code]} pixels, the face {degrees} off",
        measured,
    )


def move_arm_away(body: Embodiment) -> Program:
    """Stretch the arm out, away from the body: the hand must reach its pose within 1 cm."""
    return (yield from _reach_pose(body, "move the arm away", body.away_pose()))


def move_arm_toward(body: Embodiment) -> Program:
    """Draw the arm in, toward the body: the hand must reach its pose within 1 cm."""
    return (yield from _reach_pose(body, "move the arm toward the body", body.toward_pose()))


def _reach_pose(body: Embodiment, name: str, target: tuple[np.ndarray, np.ndarray]) -> Program:
    try:
        moves = body.plan([raise_hand(body), Step(name, target, tolerance=HAND_TOLERANCE)])
    except Unreachable as error:
        return Outcome(False, str(error))
    failure = yield from perform(moves)
    error = exact.norm(body.tool_pose()[0] - target[0])
    measured = {"hand_error": error}
    if failure:
        return Outcome(False, failure, measured)
    return Outcome(True, f"the hand is {error * 100:.1f} cm from its target", measured)


def open_hand(body: Embodiment) -> Program:
    """Open the hand: it must end open (and so hold nothing)."""
    failure = yield from perform(body.open_hand())
    return _hand_outcome(body, failure, closed=False)


def close_hand(body: Embodiment) -> Program:
    """Close the hand: it must end closed (on the object, if the hand was around it)."""
    failure = yield from perform(body.close_hand())
    return _hand_outcome(body, failure, closed=True)


def _hand_outcome(body: Embodiment, failure: str | None, closed: bool) -> Outcome:
    state = "closed" if closed else "open"
    if failure:
        return Outcome(False, failure)
    if body.hand_closed() != closed:
        return Outcome(False, f"the hand did not end {state}")
    holding = " on the object" if closed and body.holding() else ""
    note = f"; {body.hand_note()}" if body.hand_note() else ""
    return Outcome(True, f"the hand is {state}{holding}{note}")


MOTOR_PROGRAMS: dict[str, Callable[[Embodiment], Program]] = {
    "push": push,
    "pull": pull,
    "grasp": grasp,
    "release": release,
    "stop": stop,
    "smile": _expression("smile"),
    "frown": _expression("frown"),
    "neutral": _expression("neutral"),
    "move_arm_away": move_arm_away,
    "move_arm_toward": move_arm_toward,
    "open_hand": open_hand,
    "close_hand": close_hand,
    "perceive": perceive,
}
"""Motor program name -> program; the names are :data:`sim.names.MOTOR_PROGRAM_NAMES`."""

assert tuple(MOTOR_PROGRAMS) == MOTOR_PROGRAM_NAMES
