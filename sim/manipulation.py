"""The motor programs that act on the object: PUSH, PULL, GRASP and RELEASE.

Each works from whatever state the program before left: the object in hand or on the table,
the arm anywhere. Hand targets are planned for several hand orientations in turn (the
embodiment's, best first) until one is reachable with the arm out of the way.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator
from dataclasses import replace

import numpy as np

from sim import exact
from sim.embodiment import Embodiment, Step, Unreachable
from sim.motion import SETTLED_SPEED, Hold, JointMove, Motion, MotionResult
from sim.outcome import Outcome, Program, fallen, perform, settle, table_check
from sim.preshape import known_object
from sim.world import ON_TABLE_GAP

DISPLACEMENT = 0.05
"""m: PUSH must leave the object at least this much further from the robot, PULL nearer."""
TRAVEL = {1.0: 0.09, -1.0: 0.07}
"""m the hand travels beyond first contact when pushing (1.0) or pulling (-1.0). Pulled, the
object ends about 7 cm nearer: 2 cm nearer still, it would lie too close to the body for the
arm to reach above it with the hand open, and a GRASP after the PULL (RECEIVE) would fail."""
GAP = 0.02
"""m between the hand and the object before a push or pull starts."""
CLEARANCE = 0.025
"""m the hand keeps above the object's top when passing over it."""
RETRACT = {1.0: (0.02, 0.02), -1.0: (CLEARANCE, 0.0)}
"""m the hand rises and draws back from the object (up, back) once it has pushed (1.0) or
pulled (-1.0) it: lifted straight up at the far end of a push, it was out of the arm's reach;
drawn back after a pull, the fingers dragged a 4.5 cm cube back with them (it ended 4.3 to
4.9 cm nearer instead of 5)."""
LIFT = 0.05
"""m GRASP lifts the object; it must rise with the hand by 80 % of that."""
WEIGH_TIME = 0.25
"""s GRASP holds the lifted object still, averaging the force the hand bears."""
SETTLE_LIMIT = 0.5
"""s GRASP then waits at most for the grip to settle: it ends once every joint is still (below
``SETTLED_SPEED`` over a window), as an arm move does, so that the STOP after it does not
measure the fingers still closing on the object (they settled 0.01 rad in STOP's first 0.25 s,
and STOP failed on a firmly held cube). A grip still moving after it is STOP's to judge."""
DESCENT_SPEED = 0.3
"""rad/s: the peak joint speed of GRASP's descent onto the object (a guarded move): at the
arm's full speed the hand met the object with a knock that set a ball rolling out of it."""
SUPPORT_MARGIN = 0.01
"""m a held object slid along the table keeps between its side and the table's edge: let go
nearer, it tips over the edge (a held cube slid to 0.5 mm inside the far edge fell to the floor
as RELEASE opened the hand)."""
TABLE_MARGIN = 0.008
"""m between the hand's lowest point and the table top when the hand sweeps the table."""

UP = np.array([0.0, 0.0, 1.0])


def _radial(body: Embodiment) -> tuple[np.ndarray, float]:
    """The horizontal unit vector from the robot to the object, and its angle."""
    x, y, _ = body.world.object_position()
    angle = math.atan2(y - body.origin[1], x - body.origin[0])
    return np.array([math.cos(angle), math.sin(angle), 0.0]), angle


def _object_half(body: Embodiment) -> float:
    """Half the object's size as the robot knows it: as its camera measured it, if it looked
    (PERCEIVE), otherwise as the scene gives it."""
    known = known_object(body)
    assert known is not None
    return known[1] / 2


def _object_rise(body: Embodiment) -> float:
    """Half the object's height as the robot knows it: its known half-size, scaled by the
    height over the width as the scene gives them (a tall can, a flat box)."""
    spec = body.world.target
    assert spec is not None
    return _object_half(body) * (spec.extents[2] / spec.width)


def raise_hand(body: Embodiment, then: np.ndarray | None = None) -> Step:
    """Lift the hand straight up, as it is turned now, until it clears the object where it
    started, the other objects and the table (also when turned as ``then``, the orientation
    of the step after)."""
    position, orientation = body.kinematics.tool_pose(body.targets)
    world = body.world
    top = world.support + 2 * _object_rise(body) if world.target else world.scene.table.height
    top = max(top, world.neighbours_top()) if world.others else top
    bottom = max(body.extent(turn, -UP) for turn in (orientation, then) if turn is not None)
    height = max(position[2], top + bottom + CLEARANCE)
    target = (np.array([position[0], position[1], height]), orientation)
    return Step("raise the hand", target)


def _leanings(body: Embodiment) -> tuple[bool, ...]:
    """Whether to plan leaning, in the order tried: first with the arm as it usually moves,
    then, if the kinematics has a second weighing, leaning (the torso turning and bending too,
    :meth:`~sim.kinematics.Kinematics.leaning`) where the arm alone falls short."""
    return (False, True) if body.kinematics.lean is not None else (False,)


def _plan(body: Embodiment, steps: list[Step]) -> list[JointMove]:
    """``body.plan(steps)``, leaning if the arm alone cannot reach."""
    failure = Unreachable("nothing to plan")
    for lean in _leanings(body):
        try:
            with body.kinematics.leaning(lean):
                return body.plan(steps)
        except Unreachable as error:
            failure = error
    raise failure


def _try_orientations(
    body: Embodiment, use: str, direction: float, steps: Callable[[np.ndarray], list[Step]]
) -> list[JointMove]:
    """The moves of the first hand orientation for which every step is reachable; leaning
    only if none is reachable without. If none is, the reason is the last orientation's, or
    the first that another object of the scene was in the way of (what a crowded table
    stopped)."""
    failure = Unreachable(f"no hand orientation reaches for {use}")
    for lean in _leanings(body):
        for orientation in body.hand_orientations(use, direction):
            try:
                with body.kinematics.leaning(lean):
                    return body.plan(steps(orientation))
            except Unreachable as error:
                failure = failure if failure.crowded else error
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
    if not body.holding() and (gone := fallen(world)):
        return Outcome(False, f"{name}: {gone}")
    if not body.holding():
        # A closed hand sweeps: the object could slip between open fingers.
        failure = yield from perform(body.close_hand())
        if failure:
            return Outcome(False, f"{name}: {failure}")
    try:
        moves = (_slide_held if body.holding() else _sweep)(body, sign, name)
    except Unreachable as error:
        return Outcome(False, f"{name}: {error}")
    failure = yield from perform(moves)
    if failure:
        return Outcome(False, f"{name}: {failure}")
    unsettled = None if body.holding() else (yield from settle(world))
    moved = sign * (world.distance_from(body.origin) - before)
    measured = {"moved": moved, "object_speed": world.object_speed()}
    where = "further from" if sign > 0 else "nearer"
    held = " (held)" if body.holding() else ""
    off_table = table_check(world)
    if off_table:
        return Outcome(False, f"{name}: {off_table}{held}", measured)
    if unsettled:
        return Outcome(False, f"{name}: {unsettled}", measured)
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
    half, rise = _object_half(body), _object_rise(body)
    table = world.support

    def steps(orientation: np.ndarray) -> list[Step]:
        bottom = body.extent(orientation, -UP)
        # What meets the object is the part of the hand below the object's top.
        lead = body.extent(orientation, sign * radial, below=2 * rise - bottom - TABLE_MARGIN)
        low = table + bottom + TABLE_MARGIN
        high = table + 2 * rise + bottom + CLEARANCE
        contact = centre - sign * radial * (half + lead)
        start = np.array([*(contact - sign * radial * GAP)[:2], low])
        end = np.array([*(contact + sign * radial * TRAVEL[sign])[:2], low])
        up, back = RETRACT[sign]
        return [
            raise_hand(body, orientation),
            Step(
                "move the hand above the start",
                (np.array([*start[:2], high]), orientation),
                approach=True,
            ),
            Step("lower the hand beside the object", (start, orientation), approach=True),
            Step(f"{name} the object", (end, orientation)),
            Step("lift the hand", (end + UP * up - sign * radial * back, orientation)),
        ]

    return _try_orientations(body, name, direction, steps)


def _slide_held(body: Embodiment, sign: float, name: str) -> list[JointMove]:
    """With the object in hand: set it down on the table and slide it along (as far as the
    table leaves it supported, at most ``TRAVEL``), turning the hand on the way if it cannot
    reach as it is."""
    world = body.world
    radial, direction = _radial(body)
    position, orientation = body.kinematics.tool_pose(body.targets)
    drop = world.object_position()[2] - _object_rise(body) - world.support
    down = position - UP * drop
    room = _room(body, sign * radial) - _object_half(body) - SUPPORT_MARGIN
    travel = min(TRAVEL[sign], room)
    if travel < DISPLACEMENT + SUPPORT_MARGIN:
        edge = (room + SUPPORT_MARGIN) * 100
        raise Unreachable(
            f"the table's edge is {edge:.1f} cm beyond the object's side: slid the"
            f" {DISPLACEMENT * 100:.0f} cm needed, it would be left"
            f" {max(edge - DISPLACEMENT * 100, 0.0):.1f} cm from the edge (held objects are let"
            f" go at least {SUPPORT_MARGIN * 100:.0f} cm inside it, or they tip off)"
        )
    failure = Unreachable(f"no hand orientation slides the object for {name}")
    for turn in [orientation, *body.hand_orientations(name, direction)]:
        try:
            return body.plan(
                [
                    Step("set the object on the table", (down, orientation),
                         until=world.object_on_table),
                    Step("slide the object", (down + sign * radial * travel, turn)),
                ]
            )  # fmt: skip
        except Unreachable as error:
            failure = error
    raise failure


def _room(body: Embodiment, heading: np.ndarray) -> float:
    """m from the object's centre to the table top's edge along horizontal ``heading``."""
    table = body.world.scene.table
    x, y, _ = body.world.object_position()
    bounds = ((table.near_edge, table.near_edge + table.size[0]), (-table.size[1] / 2,
              table.size[1] / 2))  # fmt: skip
    room = np.inf
    for value, (low, high), step in zip((x, y), bounds, heading[:2], strict=True):
        if step > 1e-9:
            room = min(room, (high - value) / step)
        elif step < -1e-9:
            room = min(room, (low - value) / step)
    return float(room)


def grasp(body: Embodiment) -> Program:
    """Take hold of the object from above: it must be attached and rise with the hand.

    The hand's ways of taking hold (:meth:`~sim.embodiment.Embodiment.grasp_count`) are tried
    in turn while one fails with the object left on the table, as a robot that feels the
    object not come up with its hand tries again; each try is judged as strictly as the last,
    and the outcome says which try held and why the ones before failed."""
    world = body.world
    if world.object is None:
        return _no_object("grasp")
    if body.holding():
        return (yield from _lift(body))
    if gone := fallen(world):
        return Outcome(False, f"grasp: {gone}")
    earlier: list[str] = []
    tries = body.grasp_count()
    for attempt in range(tries):
        body.grasp_attempt = attempt
        failure = yield from _take_hold(body)
        outcome = Outcome(False, f"grasp: {failure}") if failure else (yield from _lift(body))
        if outcome.achieved or not world.object_on_table() or attempt + 1 == tries:
            break
        earlier.append(f"try {attempt + 1}: {outcome.reason.removeprefix('grasp: ')}")
    measured = {**outcome.measured, "tries": float(len(earlier) + 1)}
    if not earlier:
        return replace(outcome, measured=measured)
    reason = f"{outcome.reason} (try {len(earlier) + 1}; {'; '.join(earlier)})"
    return Outcome(outcome.achieved, reason, measured)


def _lift(body: Embodiment) -> Program:
    """Lift the object in hand and weigh it: it must be held and have risen with the hand."""
    world = body.world
    start_object = world.object_position()[2]
    start_hand = body.tool_pose()[0][2]
    position, orientation = body.kinematics.tool_pose(body.targets)
    try:
        lift = _plan(body, [Step("lift the object", (position + UP * LIFT, orientation))])
    except Unreachable as error:
        return Outcome(False, f"grasp: {error}")
    failure = yield from perform(lift)
    weighing = Weighing()
    if not failure:
        yield weighing
    rise = world.object_position()[2] - start_object
    measured = {
        "rise": rise,
        "hand_rise": body.tool_pose()[0][2] - start_hand,
        "load": weighing.load,
    }
    if failure:
        return Outcome(False, f"grasp: {failure}", measured)
    contacts = body.hand_contacts()
    if not body.holding():
        return Outcome(
            False,
            f"grasp: the hand does not hold the object after lifting: {contacts}"
            f" (it rose {rise * 100:.1f} cm; holding needs the thumb and a finger on opposing"
            " sides)",
            measured,
        )
    if rise < 0.8 * LIFT:
        return Outcome(
            False,
            f"grasp: the object rose only {rise * 100:.1f} cm with the hand"
            f" (needs {0.8 * LIFT * 100:.0f} cm of the hand's {LIFT * 100:.0f}); {contacts}",
            measured,
        )
    return Outcome(
        True,
        f"the object is held and rose {rise * 100:.1f} cm with the hand; {contacts};"
        f" the hand bears {weighing.load:.2f} N",
        measured,
    )


class Weighing(Hold):
    """Hold the lifted object still for ``WEIGH_TIME`` and average the hand's load on it (the
    contacts' forces fluctuate from step to step): ``load`` (N), its weight when held; then
    until the grip has settled (at most ``SETTLE_LIMIT``)."""

    def __init__(self) -> None:
        super().__init__("weigh the object in the hand", WEIGH_TIME)
        self.samples: list[float] = []

    @property
    def timeout(self) -> float:
        return WEIGH_TIME + SETTLE_LIMIT

    @property
    def load(self) -> float:
        return float(np.mean(self.samples)) if self.samples else 0.0

    def tick(self, body: Embodiment, elapsed: float) -> MotionResult | None:
        self.samples.append(body.hand_load())
        if super().tick(body, elapsed) is None:
            return None
        return MotionResult(True) if self.speed < SETTLED_SPEED else None


def _take_hold(body: Embodiment) -> Generator[Motion, MotionResult, str | None]:
    """Raise the hand clear, open it, reach above the object, descend until touching it (or
    around it), close the hand."""
    try:
        clear = _plan(body, [raise_hand(body)])
    except Unreachable as error:
        return str(error)
    # Opening only once clear of the object: opening fingers beside it would push it away.
    failure = yield from perform([*clear, *body.preshape_hand()])
    if failure:
        return failure
    world = body.world
    centre = world.object_position()
    _, direction = _radial(body)
    top = centre[2] + _object_rise(body)
    depth, stop_early = body.grasp_descent(_object_half(body))

    def steps(orientation: np.ndarray) -> list[Step]:
        bottom = body.extent(orientation, -UP)
        rotation = np.array(body.client.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        offset = exact.matmul(rotation, [*body.grasp_point(), 0.0])
        hover = np.array([centre[0] - offset[0], centre[1] - offset[1], top + bottom + CLEARANCE])
        return [
            raise_hand(body, orientation),
            Step("reach above the object", (hover, orientation), approach=True),
            Step(
                "descend onto the object",
                (hover - UP * (CLEARANCE + depth), orientation),
                until=stop_early,
                speed=DESCENT_SPEED,
            ),
        ]

    try:
        moves = _try_orientations(body, "grasp", direction, steps)
    except Unreachable as error:
        return str(error)
    failure = yield from perform(moves)
    if failure:
        return failure
    touched = body.touching()
    yield from perform(body.grasp_hand())
    if not body.holding():
        never = "" if touched else " (the hand never touched it on the way down)"
        return f"the hand closed but does not hold the object: {body.hand_contacts()}{never}"
    return None


def release(body: Embodiment) -> Program:
    """Let go of the object: it must be free of the hand and at rest on the table (or on the
    object it was stacked on)."""
    world = body.world
    if world.object is None:
        return _no_object("release")
    held = body.holding()
    moves: list[Motion] = []
    if held:
        position, orientation = body.kinematics.tool_pose(body.targets)
        drop = world.object_position()[2] - _object_rise(body) - world.support
        try:
            moves += _plan(
                body,
                [Step("set the object down", (position - UP * drop, orientation),
                      until=world.object_on_table)],
            )  # fmt: skip
        except Unreachable as error:
            return Outcome(False, f"release: {error}")
    failure = yield from perform(moves + (body.let_go_hand() if held else body.open_hand()))
    if failure:
        return Outcome(False, f"release: {failure}")
    if held:
        try:
            away = _plan(body, [raise_hand(body)])
        except Unreachable as error:
            return Outcome(False, f"release: {error}")
        failure = yield from perform(away)
        if failure:
            return Outcome(False, f"release: {failure}")
    unsettled = yield from settle(world)
    measured = {"object_speed": world.object_speed()}
    if body.holding():
        contacts = body.hand_contacts()
        return Outcome(False, f"release: the object is still held ({contacts})", measured)
    off_table = table_check(world)
    if off_table:
        return Outcome(False, f"release: {off_table}", measured)
    if unsettled:
        return Outcome(False, f"release: {unsettled}", measured)
    note = "" if held else " (nothing was held)"
    bottom = world.client.getAABB(world.object)[0][2]
    on = "the table" if bottom - world.scene.table.height <= ON_TABLE_GAP else world.support_name
    return Outcome(True, f"the object is free and at rest on {on}{note}", measured)
