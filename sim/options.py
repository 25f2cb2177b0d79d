"""How an episode runs: every option of :func:`sim.simulate` (and of
:func:`groundwork.app.robot.run_word`, which passes them on) in one object, so that a new
option is added in one place. Plain data; nothing here imports PyBullet.

>>> RunOptions(seed=3).seed, RunOptions().robot
(3, 'icub')
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sim.recording import CameraChoice
    from sim.scene import Scene


@dataclass(frozen=True)
class RunOptions:
    """The robot, the world and what is recorded of an episode."""

    robot: str = "icub"
    """A name of :data:`sim.robots.ROBOTS`."""
    seed: int | None = 0
    """Places the object: ``numpy.random.default_rng(seed)`` within the scene's region (None
    draws fresh entropy); the same seed gives the same episode, bit for bit."""
    scene: Scene | None = None
    """The table, objects and viewer (None: the default scene)."""
    object: str | None = None
    """The name of the scene's object the words act on (None: the first listed); the others
    are judged too (:mod:`sim.neighbours`)."""
    gui: bool = False
    """PyBullet's window, in real time."""
    stop_on_failure: bool = False
    """After the first outcome not achieved, run nothing more."""
    camera: CameraChoice = None
    """What the recording sees: a view of :data:`sim.recording.VIEWS` or an (eye, target)."""
    size: tuple[int, int] = (640, 480)
    """Pixels (width, height) of each recorded frame."""
    frames: Path | None = None
    """A directory for the frames (refused if it holds anything, unless ``force``)."""
    video: Path | None = None
    """A ``.mp4`` or ``.gif`` of the same."""
    force: bool = False
    """Replace recordings that exist."""
    trajectory: bool = False
    """Record joints, hand and object (:class:`sim.episode.Trajectory`)."""
    self_collision: bool = False
    """The robot's links collide with each other (but each with its ancestors)."""
    hand: str | None = None
    """How the robot holds, when it has a choice: iCub's ``"fingers"`` (contact and friction,
    its default) or ``"magnet"`` (a constraint; every episode that uses it says so)."""
