"""Simulated bodies that run plans of motor programs (PyBullet, imported only when needed).

A plan is an ordered list of motor program names (:data:`MOTOR_PROGRAM_NAMES`); ``simulate``
runs it on the seated iCub (or the Franka Panda, or any robot of :data:`ROBOTS`) at a table
with one object or several (acting on one of them), and returns an :class:`Episode`: one
record per action, each with its physical outcome checked. A :class:`Simulator` keeps the
robot loaded for many episodes.

>>> import sim
>>> sim.MOTOR_PROGRAM_NAMES[:4]
('push', 'pull', 'grasp', 'release')
"""

from importlib import import_module
from typing import TYPE_CHECKING

from sim.names import MOTOR_PROGRAM_NAMES

if TYPE_CHECKING:
    from sim.episode import ActionRecord, Episode, Trajectory
    from sim.errors import MissingPackageError, SceneError, SimError, UnknownMotorProgramError
    from sim.options import RunOptions
    from sim.robots import ROBOTS
    from sim.run import Simulator, simulate
    from sim.scene import Region, Scene, SceneObject, Table, load_scene

_HOMES = {
    "ActionRecord": "sim.episode",
    "Episode": "sim.episode",
    "Trajectory": "sim.episode",
    "MissingPackageError": "sim.errors",
    "SceneError": "sim.errors",
    "SimError": "sim.errors",
    "UnknownMotorProgramError": "sim.errors",
    "RunOptions": "sim.options",
    "ROBOTS": "sim.robots",
    "Simulator": "sim.run",
    "simulate": "sim.run",
    "Region": "sim.scene",
    "Scene": "sim.scene",
    "SceneObject": "sim.scene",
    "Table": "sim.scene",
    "load_scene": "sim.scene",
}
"""Where each name lives: imported on first use, so ``from sim.names import ...`` (``kb validate``,
``kb train``) loads none of the simulator."""


def __getattr__(name: str) -> object:
    """A name of ``_HOMES`` from its module, or a submodule (``sim.run``), imported now."""
    if name in _HOMES:
        return getattr(import_module(_HOMES[name]), name)
    try:
        return import_module(f"sim.{name}")
    except ModuleNotFoundError as error:
        if error.name != f"sim.{name}":
            raise
        raise AttributeError(f"module 'sim' has no attribute {name!r}") from None


__all__ = [
    "MOTOR_PROGRAM_NAMES",
    "ROBOTS",
    "ActionRecord",
    "Episode",
    "MissingPackageError",
    "Region",
    "RunOptions",
    "Scene",
    "SceneError",
    "SceneObject",
    "SimError",
    "Simulator",
    "Table",
    "Trajectory",
    "UnknownMotorProgramError",
    "load_scene",
    "simulate",
]
