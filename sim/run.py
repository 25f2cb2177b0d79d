"""Run a plan (an ordered list of motor program names) on a simulated body: the one function
the command line needs.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sim.episode import Episode
from sim.errors import SimError, UnknownMotorProgramError
from sim.names import MOTOR_PROGRAM_NAMES
from sim.scene import Scene

if TYPE_CHECKING:
    from sim.embodiment import Embodiment
    from sim.world import World

ROBOTS = ("icub", "panda")
"""The embodiments, by name; iCub is the paper's robot."""


def simulate(
    plan: Sequence[str],
    robot: str = "icub",
    seed: int | None = 0,
    scene: Scene | None = None,
    gui: bool = False,
    stop_on_failure: bool = False,
    frames: Path | None = None,
    video: Path | None = None,
    trajectory: bool = False,
    self_collision: bool = False,
) -> Episode:
    """Run ``plan`` on ``robot`` at the table of ``scene`` and return the episode.

    The object's start is drawn from ``numpy.random.default_rng(seed)`` within the scene's
    region (``seed=None`` draws fresh entropy); the same seed gives the same episode, bit for
    bit. ``frames`` (a directory) and ``video`` (``.mp4`` or ``.gif``) save what a camera
    sees; ``trajectory`` records joints, hand and object along the way.

    >>> episode = simulate(["smile", "stop"], seed=1)
    >>> [(action.name, action.achieved) for action in episode.actions]
    [('smile', True), ('stop', True)]
    """
    for name in plan:
        if name not in MOTOR_PROGRAM_NAMES:
            raise UnknownMotorProgramError(name, MOTOR_PROGRAM_NAMES)
    if robot not in ROBOTS:
        raise SimError(f"unknown robot {robot!r}; choose from {', '.join(ROBOTS)}")
    # Heavy imports here: importing sim (or sim.run) needs no PyBullet.
    from sim.queue import ActionQueue, Observer
    from sim.recording import Camera, FrameRecorder, RealTime, TrajectoryRecorder
    from sim.world import World

    scene = scene or Scene()
    rng = np.random.default_rng(seed)
    start = scene.object.place(rng) if scene.object is not None else None
    world = World(scene, start, gui=gui)
    recorder = FrameRecorder(Camera(), frames, video) if frames or video else None
    tracker = TrajectoryRecorder() if trajectory else None
    body: Embodiment | None = None
    try:
        body = embodiment(robot, world, self_collision)
        observers: list[Observer] = [o for o in (recorder, tracker) if o is not None]
        if gui:
            observers.append(RealTime())
        queue = ActionQueue(world, body, observers)
        for name in plan:
            queue.push_action(name)
        records = queue.run(stop_on_failure=stop_on_failure)
    finally:
        if recorder is not None:
            recorder.close()
        if body is not None:
            body.close()
        world.close()
    return Episode(
        robot=robot,
        seed=seed,
        object_start=start,
        actions=tuple(records),
        trajectory=tracker.trajectory() if tracker is not None else None,
    )


def embodiment(robot: str, world: World, self_collision: bool) -> Embodiment:
    """The embodiment ``robot`` loaded into ``world``."""
    if robot == "panda":
        from sim.panda import Panda

        return Panda(world, self_collision=self_collision)
    from sim.icub import ICub

    return ICub(world, self_collision=self_collision)
