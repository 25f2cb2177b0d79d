"""Simulated bodies that run plans of motor programs (PyBullet, imported only when needed).

A plan is an ordered list of motor program names (:data:`MOTOR_PROGRAM_NAMES`); ``simulate``
runs it on the seated iCub (or the Franka Panda, or any robot of :data:`ROBOTS`) at a table
with one object, and returns an :class:`Episode`: one record per action, each with its
physical outcome checked. A :class:`Simulator` keeps the robot loaded for many episodes.

>>> import sim
>>> sim.MOTOR_PROGRAM_NAMES[:4]
('push', 'pull', 'grasp', 'release')
"""

from sim.episode import ActionRecord, Episode, Trajectory
from sim.errors import MissingPackageError, SceneError, SimError, UnknownMotorProgramError
from sim.names import MOTOR_PROGRAM_NAMES
from sim.robots import ROBOTS
from sim.run import Simulator, simulate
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
    "Simulator",
    "Table",
    "Trajectory",
    "UnknownMotorProgramError",
    "load_scene",
    "simulate",
]
