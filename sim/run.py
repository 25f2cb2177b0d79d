"""Run a plan (an ordered list of motor program names) on a simulated body.

:class:`Simulator` loads a robot into a world once and runs any number of episodes on it,
restoring the world between them (what a sweep such as ``kb evaluate`` needs: loading iCub is
most of an episode's setup), or continuing the world as the last one left it (``kb decide``:
the word the robot chose runs where PERCEIVE left the robot and the object);
:func:`simulate` runs one episode in a new simulator, or continues one.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from dataclasses import replace
from types import TracebackType
from typing import TYPE_CHECKING

from groundwork.files import atomic_path
from sim.assets import cache_dir
from sim.episode import ActionRecord, Episode
from sim.errors import UnknownMotorProgramError, UsageError
from sim.names import MOTOR_PROGRAM_NAMES
from sim.options import RunOptions
from sim.robots import ROBOTS
from sim.scene import Scene

if TYPE_CHECKING:
    from sim.embodiment import Embodiment
    from sim.queue import Observer
    from sim.world import World


SETTLE_STEPS = 120
"""Physics steps (0.5 s) the robot settles for at home before the world is remembered."""


class Simulator:
    """``robot`` (a name of :data:`sim.robots.ROBOTS`) seated at the table of ``scene``.

    Every :meth:`run` starts from the state the world had once the robot was loaded, with the
    episode's object placed last, so an episode gives the same result, bit for bit, whether it
    is the first of the simulator or the hundredth. Close it (or use it as a context manager)
    to release PyBullet.
    """

    def __init__(
        self,
        robot: str = "icub",
        scene: Scene | None = None,
        gui: bool = False,
        self_collision: bool = False,
        hand: str | None = None,
    ) -> None:
        factory = ROBOTS.load(robot)  # an unknown name fails here, before PyBullet starts
        from sim.world import World

        self.robot = robot
        self.scene = scene or Scene()
        self.gui = gui
        self.world: World = World(self.scene.without_objects(), None, gui=gui)
        try:
            options = {"hand": hand} if hand is not None else {}
            self.body: Embodiment = factory(self.world, self_collision=self_collision, **options)
        except BaseException:
            self.world.close()
            raise
        # The robot settles under gravity on its motors before the state every episode starts
        # from is taken: a STOP at the start of an episode finds it still.
        settle(self.world, self.body, (robot, self_collision, hand))
        self.world.remember()

    def __enter__(self) -> Simulator:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()

    def close(self) -> None:
        """Release the robot's kinematic twin and the world's PyBullet client."""
        self.body.close()
        self.world.close()

    def run(
        self,
        plan: Sequence[str],
        seed: int | None = 0,
        scene: Scene | None = None,
        stop_on_failure: bool = False,
        observers: Sequence[Observer] = (),
        trajectory: bool = False,
        on_action: Callable[[ActionRecord], None] | None = None,
        restart: bool = True,
        target: str | None = None,
    ) -> Episode:
        """Run ``plan`` on the object called ``target`` (None: the first) among the objects
        of ``scene`` (default: the simulator's), placed by ``numpy.random.default_rng(seed)``
        (``None`` draws fresh entropy). Without ``restart`` the episode continues the world as
        the last one left it (robot, objects and clock; ``scene`` and ``target`` must then be
        None, ``seed`` only names the episode, and ``object_start`` is where the object is
        now).

        ``observers`` see the world after every physics step (cameras, recorders);
        ``trajectory`` records joints, hand and object; ``on_action`` is called with each
        action's record as soon as it is over.
        """
        check_plan(plan)
        from sim.queue import ActionQueue
        from sim.recording import RealTime, TrajectoryRecorder

        if restart:
            scene = scene or self.scene
            if scene.table != self.scene.table:
                raise UsageError(
                    "a simulator keeps the table it was built with; build another for this scene"
                )
            scene.named(target)  # an unknown name fails here, before anything moves
            starts = scene.arrange(seed)
            self.body.restart(scene, starts, target)
            name = self.world.target_name
            start = None if name is None else (starts[name][0], starts[name][1])
        else:
            assert scene is None and target is None, "a continued episode keeps its world"
            start = self._object_now()
        tracker = TrajectoryRecorder() if trajectory else None
        watching: list[Observer] = [*observers, *([tracker] if tracker else [])]
        if self.gui:
            watching.append(RealTime())
        queue = ActionQueue(self.world, self.body, watching)
        for name in plan:
            queue.push_action(name)
        records = queue.run(stop_on_failure=stop_on_failure, on_action=on_action)
        return Episode(
            robot=self.robot,
            hand=self.body.hand_kind,
            seed=seed,
            object_start=start,
            actions=tuple(records),
            trajectory=tracker.trajectory() if tracker is not None else None,
        )

    def _object_now(self) -> tuple[float, float] | None:
        """The object's (x, y) now, if there is one."""
        if self.world.object is None:
            return None
        x, y, _ = self.world.object_position()
        return float(x), float(y)


def settle(world: World, body: Embodiment, setup: tuple[object, ...]) -> None:
    """Let ``body`` settle for ``SETTLE_STEPS`` under gravity on its motors.

    The settled state is kept in the cache as a ``.bullet`` file, named by a digest of the
    bodies in the world (every joint, mass and collision shape) and of ``setup``: a later
    simulator of the same world restores it instead of simulating. The first one restores it
    too, right after saving it, so that every simulator starts from the very same state.
    """
    client = world.client
    path = cache_dir() / "settled" / f"{_world_digest(world, setup)}.bullet"
    if not path.is_file():
        for _ in range(SETTLE_STEPS):
            body.apply()
            world.step()
        with atomic_path(path) as temporary:
            client.saveBullet(str(temporary))
    client.restoreState(fileName=str(path))


def _world_digest(world: World, setup: tuple[object, ...]) -> str:
    client = world.client
    parts: list[object] = [setup, SETTLE_STEPS, client.getAPIVersion(), world.scene.table]
    for index in range(client.getNumBodies()):
        uid = client.getBodyUniqueId(index)
        parts.append(client.getBasePositionAndOrientation(uid))
        parts.append(client.getCollisionShapeData(uid, -1))
        for joint in range(client.getNumJoints(uid)):
            parts.append(client.getJointInfo(uid, joint))
            parts.append(client.getDynamicsInfo(uid, joint))
            parts.append(client.getCollisionShapeData(uid, joint))
            parts.append(client.getJointState(uid, joint)[:2])
    return hashlib.sha256(repr(parts).encode()).hexdigest()[:24]


def object_start(
    scene: Scene, seed: int | None, target: str | None = None
) -> tuple[float, float] | None:
    """Where ``seed`` places the object called ``target`` (None: the first) of ``scene``, as
    (x, y) (None: the table is empty)."""
    spec = scene.named(target)
    if spec is None:
        return None
    x, y, _ = scene.arrange(seed)[str(spec.name)]
    return (x, y)


def check_plan(plan: Sequence[str]) -> None:
    """Refuse a plan naming a motor program there is none of, before anything runs."""
    for name in plan:
        if name not in MOTOR_PROGRAM_NAMES:
            raise UnknownMotorProgramError(name, MOTOR_PROGRAM_NAMES)


def simulate(
    plan: Sequence[str],
    options: RunOptions | None = None,
    on_action: Callable[[ActionRecord], None] | None = None,
    simulator: Simulator | None = None,
) -> Episode:
    """Run ``plan`` as ``options`` say (:class:`sim.options.RunOptions`: the robot, the scene,
    the seed that places the object, what is recorded) and return the episode.

    ``on_action`` gets each action's record as soon as it is over. With ``simulator`` the
    episode continues that simulator's world as its last episode left it, without restarting
    it (the options' ``robot``, ``scene``, ``object``, ``gui``, ``self_collision`` and
    ``hand`` are then the simulator's).

    >>> episode = simulate(["smile", "stop"], RunOptions(seed=1))
    >>> [(action.name, action.achieved) for action in episode.actions]
    [('smile', True), ('stop', True)]
    """
    options = options or RunOptions()
    check_plan(plan)
    from sim.recording import FrameRecorder

    recorder = (
        FrameRecorder(options.camera, options.frames, options.video, size=options.size,
                      force=options.force)
        if options.frames is not None or options.video is not None
        else None
    )  # fmt: skip
    with ExitStack() as stack:
        restart = simulator is None
        if simulator is None:
            simulator = stack.enter_context(
                Simulator(options.robot, options.scene, gui=options.gui,
                          self_collision=options.self_collision, hand=options.hand)
            )  # fmt: skip
        observers = [recorder] if recorder is not None else []
        if recorder is not None:
            stack.enter_context(recorder)
        episode = simulator.run(
            plan, options.seed, stop_on_failure=options.stop_on_failure, observers=observers,
            trajectory=options.trajectory, on_action=on_action, restart=restart,
            target=options.object if restart else None,
        )  # fmt: skip
    if recorder is None:
        return episode
    return replace(episode, files=tuple(recorder.written))


def embodiment(robot: str, world: World, self_collision: bool = False) -> Embodiment:
    """The embodiment ``robot`` loaded into ``world``."""
    return ROBOTS.load(robot)(world, self_collision=self_collision)
