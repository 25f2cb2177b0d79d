"""The twelve motor programs, each a small program of arm, hand and face commands with an
explicit physical outcome.

A program is a generator: it yields motions, the action queue runs each on the physics and
sends back how it ended, and the program returns an :class:`Outcome` measured on the world.
Every program starts from whatever state the one before left (object held or not, arm
anywhere) and either achieves its outcome or says why not.
"""

from __future__ import annotations

from collections.abc import Callable, Generator, Mapping
from dataclasses import dataclass, field

import numpy as np

from sim.embodiment import Embodiment, Step, Unreachable
from sim.face import EXPRESSIONS
from sim.motion import STILL_SPEED, Hold, Instant, JointMove, Motion, MotionResult
from sim.names import MOTOR_PROGRAM_NAMES


@dataclass(frozen=True)
class Outcome:
    """Whether a program achieved its physical outcome, why (or why not), what was measured."""

    achieved: bool
    reason: str
    measured: Mapping[str, float] = field(default_factory=dict)


Program = Generator[Motion, MotionResult, Outcome]
"""A running motor program: yields motions, receives their results, returns the outcome."""

DISPLACEMENT = 0.05
"""m: PUSH must leave the object at least this much further from the robot, PULL nearer."""
TRAVEL = 0.09
"""m the hand travels beyond first contact when pushing or pulling."""
GAP = 0.02
"""m between the hand and the object before a push or pull starts."""
CLEARANCE = 0.025
"""m the hand keeps above the object's top when passing over it."""
LIFT = 0.05
"""m GRASP lifts the object; it must rise with the hand by 80 % of that."""
HOLD_TIME = 1.0
"""s STOP keeps the posture."""
SETTLE_TIME = 1.0
"""s at most to wait for a released or pushed object to come to rest."""
FACE_TIME = 0.5
"""s a face program keeps the expression on before the next action (the LEDs switch at once)."""
HAND_TOLERANCE = 0.01
"""m within which MOVE_ARM_AWAY and MOVE_ARM_TOWARD must bring the hand."""
TABLE_MARGIN = 0.008
"""m between the hand's lowest point and the table top when the hand sweeps the table."""

UP = np.array([0.0, 0.0, 1.0])


def _perform(moves: list[Motion]) -> Generator[Motion, MotionResult, str | None]:
    """Run ``moves`` in turn; the reason of the first that fails, or None."""
    for move in moves:
        result = yield move
        if not result.done:
            return result.reason
    return None


def _radial(body: Embodiment) -> tuple[np.ndarray, float]:
    """The horizontal unit vector from the robot to the object, and its angle."""
    x, y, _ = body.world.object_position()
    angle = float(np.arctan2(y - body.origin[1], x - body.origin[0]))
    return np.array([np.cos(angle), np.sin(angle), 0.0]), angle


def _object_half(body: Embodiment) -> float:
    spec = body.world.scene.object
    assert spec is not None
    return spec.size / 2


def _raise(body: Embodiment, then: np.ndarray | None = None) -> Step:
    """Lift the hand straight up, as it is turned now, until it clears the object and the
    table (also when turned as ``then``, the orientation of the step after)."""
    position, orientation = body.kinematics.tool_pose(body.targets)
    table = body.world.scene.table.height
    top = table + (2 * _object_half(body) if body.world.scene.object else 0.0)
    bottom = max(body.extent(turn, -UP) for turn in (orientation, then) if turn is not None)
    height = max(position[2], top + bottom + CLEARANCE)
    target = (np.array([position[0], position[1], height]), orientation)
    return Step("raise the hand", target)


def _try_orientations(
    body: Embodiment, use: str, direction: float, steps: Callable[[np.ndarray], list[Step]]
) -> list[JointMove]:
    """The moves of the first hand orientation for which every step is reachable."""
    failure = Unreachable(f"no hand orientation reaches for {use}")
    for orientation in body.hand_orientations(use, direction):
        try:
            return body.plan(steps(orientation))
        except Unreachable as error:
            failure = error
    raise failure


def _no_object(name: str) -> Outcome:
    return Outcome(False, f"{name}: there is no object in the scene")


def push(body: Embodiment) -> Program:
    """Push the object away: it must end at least 5 cm further from the robot, on the table."""
    return (yield from _displace(body, 1.0, "push"))


def pull(body: Embodiment) -> Program:
    """Pull the object in: it must end at least 5 cm nearer the robot, on the table."""
    return (yield from _displace(body, -1.0, "pull"))


def _displace(body: Embodiment, sign: float, name: str) -> Program:
    world = body.world
    if world.object is None:
        return _no_object(name)
    before = world.distance_from(body.origin)
    if not body.holding():
        # A closed hand sweeps: the object could slip between open fingers.
        failure = yield from _perform(body.close_hand())
        if failure:
            return Outcome(False, f"{name}: {failure}")
    try:
        moves = (_slide_held if body.holding() else _sweep)(body, sign, name)
    except Unreachable as error:
        return Outcome(False, f"{name}: {error}")
    failure = yield from _perform(moves)
    if failure:
        return Outcome(False, f"{name}: {failure}")
    if not body.holding():
        yield Hold("let the object come to rest", SETTLE_TIME, until=world.object_at_rest_on_table)
    moved = sign * (world.distance_from(body.origin) - before)
    on_table = world.object_on_table()
    measured = {"moved": moved}
    where = "further from" if sign > 0 else "nearer"
    held = " (held)" if body.holding() else ""
    if not on_table:
        return Outcome(False, f"the object is no longer on the table{held}", measured)
    if moved < DISPLACEMENT:
        return Outcome(
            False,
            f"the object moved only {moved * 100:.1f} cm {where} the robot"
            f" (needs {DISPLACEMENT * 100:.0f} cm)",
            measured,
        )
    return Outcome(True, f"the object ended {moved * 100:.1f} cm {where} the robot{held}", measured)


def _sweep(body: Embodiment, sign: float, name: str) -> list[JointMove]:
    """Hand down beside the object at table height, then through it: iCub's push (ARE)."""
    world = body.world
    centre = world.object_position()
    radial, direction = _radial(body)
    half = _object_half(body)
    table = world.scene.table.height

    def steps(orientation: np.ndarray) -> list[Step]:
        bottom = body.extent(orientation, -UP)
        # What meets the object is the part of the hand below the object's top.
        lead = body.extent(orientation, sign * radial, below=2 * half - bottom - TABLE_MARGIN)
        low = table + bottom + TABLE_MARGIN
        high = table + 2 * half + body.extent(orientation, -UP) + CLEARANCE
        contact = centre - sign * radial * (half + lead)
        start = np.array([*(contact - sign * radial * GAP)[:2], low])
        end = np.array([*(contact + sign * radial * TRAVEL)[:2], low])
        return [
            _raise(body, orientation),
            Step(
                "move the hand above the start",
                (np.array([*start[:2], high]), orientation),
                approach=True,
            ),
            Step("lower the hand beside the object", (start, orientation), approach=True),
            Step(f"{name} the object", (end, orientation)),
            Step("lift the hand", (end + UP * CLEARANCE, orientation)),
        ]

    return _try_orientations(body, name, direction, steps)


def _slide_held(body: Embodiment, sign: float, name: str) -> list[JointMove]:
    """With the object in hand: set it down on the table and slide it along, turning the
    hand on the way if it cannot reach as it is."""
    world = body.world
    radial, direction = _radial(body)
    position, orientation = body.kinematics.tool_pose(body.targets)
    drop = world.object_position()[2] - _object_half(body) - world.scene.table.height
    down = position - UP * drop
    failure = Unreachable(f"no hand orientation slides the object for {name}")
    for turn in [orientation, *body.hand_orientations(name, direction)]:
        try:
            return body.plan(
                [
                    Step("set the object on the table", (down, orientation),
                         until=world.object_on_table),
                    Step("slide the object", (down + sign * radial * TRAVEL, turn)),
                ]
            )  # fmt: skip
        except Unreachable as error:
            failure = error
    raise failure


def grasp(body: Embodiment) -> Program:
    """Take hold of the object from above: it must be attached and rise with the hand."""
    world = body.world
    if world.object is None:
        return _no_object("grasp")
    if not body.holding():
        failure = yield from _take_hold(body)
        if failure:
            return Outcome(False, f"grasp: {failure}")
    start_object = world.object_position()[2]
    start_hand = body.tool_pose()[0][2]
    position, orientation = body.kinematics.tool_pose(body.targets)
    try:
        lift = body.plan([Step("lift the object", (position + UP * LIFT, orientation))])
    except Unreachable as error:
        return Outcome(False, f"grasp: {error}")
    failure = yield from _perform(lift)
    rise = world.object_position()[2] - start_object
    measured = {"rise": rise, "hand_rise": body.tool_pose()[0][2] - start_hand}
    if failure:
        return Outcome(False, f"grasp: {failure}", measured)
    if not body.holding() or rise < 0.8 * LIFT:
        return Outcome(False, f"the object rose only {rise * 100:.1f} cm with the hand", measured)
    return Outcome(True, f"the object is held and rose {rise * 100:.1f} cm with the hand", measured)


def _take_hold(body: Embodiment) -> Generator[Motion, MotionResult, str | None]:
    """Raise the hand clear, open it, reach above the object, descend until touching it (or
    around it), close the hand."""
    try:
        clear = body.plan([_raise(body)])
    except Unreachable as error:
        return str(error)
    # Opening only once clear of the object: opening fingers beside it would push it away.
    failure = yield from _perform([*clear, *body.open_hand()])
    if failure:
        return failure
    world = body.world
    centre = world.object_position()
    _, direction = _radial(body)
    top = centre[2] + _object_half(body)
    depth, stop_early = body.grasp_descent(_object_half(body))

    def steps(orientation: np.ndarray) -> list[Step]:
        bottom = body.extent(orientation, -UP)
        hover = np.array([centre[0], centre[1], top + bottom + CLEARANCE])
        return [
            _raise(body, orientation),
            Step("reach above the object", (hover, orientation), approach=True),
            Step(
                "descend onto the object",
                (hover - UP * (CLEARANCE + depth), orientation),
                until=stop_early,
            ),
        ]

    try:
        moves = _try_orientations(body, "grasp", direction, steps)
    except Unreachable as error:
        return str(error)
    failure = yield from _perform(moves)
    if failure:
        return failure
    touched = body.touching()
    yield from _perform(body.close_hand())
    if not body.holding():
        never = "" if touched else " (the hand never touched it)"
        return f"the hand closed but did not take hold of the object{never}"
    return None


def release(body: Embodiment) -> Program:
    """Let go of the object: it must be free of the hand and at rest on the table."""
    world = body.world
    if world.object is None:
        return _no_object("release")
    held = body.holding()
    moves: list[Motion] = []
    if held:
        position, orientation = body.kinematics.tool_pose(body.targets)
        drop = world.object_position()[2] - _object_half(body) - world.scene.table.height
        try:
            moves += body.plan(
                [Step("set the object down", (position - UP * drop, orientation),
                      until=world.object_on_table)]
            )  # fmt: skip
        except Unreachable as error:
            return Outcome(False, f"release: {error}")
    failure = yield from _perform(moves + body.open_hand())
    if failure:
        return Outcome(False, f"release: {failure}")
    if held:
        try:
            away = body.plan([_raise(body)])
        except Unreachable as error:
            return Outcome(False, f"release: {error}")
        failure = yield from _perform(away)
        if failure:
            return Outcome(False, f"release: {failure}")
    yield Hold("let the object come to rest", SETTLE_TIME, until=world.object_at_rest_on_table)
    speed = world.object_speed()
    measured = {"object_speed": speed}
    if body.holding():
        return Outcome(False, "the object is still attached to the hand", measured)
    if not world.object_at_rest_on_table():
        return Outcome(False, "the object is free but not at rest on the table", measured)
    note = "" if held else " (nothing was held)"
    return Outcome(True, f"the object is free and at rest on the table{note}", measured)


def stop(body: Embodiment) -> Program:
    """Hold the posture for HOLD_TIME: every joint must stay below the still speed."""
    start = body.tool_pose()[0]
    hold = Hold("hold the posture", HOLD_TIME)
    yield hold
    drift = float(np.linalg.norm(body.tool_pose()[0] - start))
    measured = {"peak_joint_speed": hold.peak_speed, "hand_drift": drift}
    if hold.peak_speed >= STILL_SPEED:
        return Outcome(
            False, f"a joint moved at {hold.peak_speed:.3f} rad/s while holding", measured
        )
    return Outcome(
        True,
        f"held still for {HOLD_TIME:g} s (peak joint speed {hold.peak_speed:.4f} rad/s)",
        measured,
    )


def _expression(name: str) -> Callable[[Embodiment], Program]:
    code = EXPRESSIONS[name]

    def program(body: Embodiment) -> Program:
        yield Instant(f"show {code}", lambda: body.face.show(name))
        yield Hold(f"keep showing {code}", FACE_TIME)
        shown = body.face.visible()
        if shown != code:
            return Outcome(False, f"the face shows {shown or 'nothing'}, not {code}")
        return Outcome(True, f"the face shows {code}")

    program.__name__ = name
    program.__doc__ = f"Show the {name} expression (iCub's emotion code {code!r}) on the face."
    return program


def move_arm_away(body: Embodiment) -> Program:
    """Stretch the arm out, away from the body: the hand must reach its pose within 1 cm."""
    return (yield from _reach_pose(body, "move the arm away", body.away_pose()))


def move_arm_toward(body: Embodiment) -> Program:
    """Draw the arm in, toward the body: the hand must reach its pose within 1 cm."""
    return (yield from _reach_pose(body, "move the arm toward the body", body.toward_pose()))


def _reach_pose(body: Embodiment, name: str, target: tuple[np.ndarray, np.ndarray]) -> Program:
    try:
        moves = body.plan([_raise(body), Step(name, target, tolerance=HAND_TOLERANCE)])
    except Unreachable as error:
        return Outcome(False, str(error))
    failure = yield from _perform(moves)
    error = float(np.linalg.norm(body.tool_pose()[0] - target[0]))
    measured = {"hand_error": error}
    if failure:
        return Outcome(False, failure, measured)
    return Outcome(True, f"the hand is {error * 100:.1f} cm from its target", measured)


def open_hand(body: Embodiment) -> Program:
    """Open the hand: it must end open (and so hold nothing)."""
    failure = yield from _perform(body.open_hand())
    return _hand_outcome(body, failure, closed=False)


def close_hand(body: Embodiment) -> Program:
    """Close the hand: it must end closed (on the object, if the hand was around it)."""
    failure = yield from _perform(body.close_hand())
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
}
"""Motor program name -> program; the names are :data:`sim.names.MOTOR_PROGRAM_NAMES`."""

assert tuple(MOTOR_PROGRAMS) == MOTOR_PROGRAM_NAMES
