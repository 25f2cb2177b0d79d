"""PyBullet, imported only when a simulation starts, and the connection every body shares."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from types import ModuleType
from typing import Any

from sim.errors import DisplayError, MissingPackageError

TIMESTEP = 1.0 / 240.0
"""Seconds of simulated time per physics step (PyBullet's default rate, 240 Hz)."""


def import_pybullet() -> ModuleType:
    """The ``pybullet`` module, or a ``MissingPackageError`` that says how to install it."""
    try:
        import pybullet
    except ImportError:
        raise MissingPackageError("pybullet", "the robot simulation") from None
    return pybullet


@contextmanager
def native_output_silenced() -> Iterator[None]:
    """Silence what PyBullet's C code prints on stdout (its URDF loader reports every merged
    link), so that ``--format json`` output stays clean. Python's own ``sys.stdout`` is
    flushed first and untouched otherwise."""
    sys.stdout.flush()
    try:
        fd = sys.__stdout__.fileno() if sys.__stdout__ else 1
        saved = os.dup(fd)
    except (OSError, ValueError):  # no real file descriptor (e.g. captured): nothing to hide
        yield
        return
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


def connect(gui: bool = False) -> Any:
    """A new PyBullet client (``DIRECT`` unless ``gui``), gravity on, fixed 240 Hz step.

    Returns a ``pybullet_utils.bullet_client.BulletClient``: every call on it goes to this
    client, so several simulations (and a kinematic twin of a robot) can coexist.
    """
    pybullet = import_pybullet()
    from pybullet_utils.bullet_client import BulletClient

    if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        # PyBullet's GUI ends the whole process when there is no X server: check first.
        raise DisplayError("--gui needs a display (DISPLAY is not set); run without --gui")
    with native_output_silenced():
        client = BulletClient(connection_mode=pybullet.GUI if gui else pybullet.DIRECT)
    client.setGravity(0, 0, -9.81)
    client.setPhysicsEngineParameter(
        fixedTimeStep=TIMESTEP, deterministicOverlappingPairs=1, numSolverIterations=50
    )
    return client
