"""Simulated bodies that run plans of motor programs (PyBullet, imported only when needed).

A plan is an ordered list of motor program names (:data:`MOTOR_PROGRAM_NAMES`); ``simulate``
runs it on the seated iCub (or the Franka Panda) at a table with one object, and returns an
:class:`Episode`: one record per action, each with its physical outcome checked.

>>> import sim
>>> sim.MOTOR_PROGRAM_NAMES[:4]
('push', 'pull', 'grasp', 'release')
"""

from sim.episode import ActionRecord, Episode, Trajectory
from sim.errors import MissingPackageError, SceneError, SimError, UnknownMotorProgramError
from sim.names import MOTOR_PROGRAM_NAMES
from sim.run import ROBOTS, simulate
from sim.scene import Region, Scene, SceneObject, Table, load_scene

__all__ = [
    "MOTOR_PROGRAM_NAMES",
    "ROBOTS",
    "ActionRecord",
    "Episode",
    "MissingPackageError",
    "Region",
    "Scene",
    "SceneError",
    "SceneObject",
    "SimError",
    "Table",
    "Trajectory",
    "UnknownMotorProgramError",
    "load_scene",
    "simulate",
]
