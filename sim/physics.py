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

SOLVER_ITERATIONS = 40
"""Iterations of PyBullet's constraint solver per step."""

SUBSTEPS = 1
"""Physics substeps per step."""


def import_pybullet() -> ModuleType:
    """The ``pybullet`` module, or a ``MissingPackageError`` that says how to install it."""
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    try:
        with native_output_silenced(streams=(1, 2)):  # its build time, printed on import
            import pybullet
    except ImportError:
        raise MissingPackageError("pybullet", "the robot simulation") from None
    return pybullet


@contextmanager
def native_output_silenced(streams: tuple[int, ...] = (1,)) -> Iterator[None]:
    """Silence what PyBullet's C code prints on the given file descriptors (1: stdout, where
    its URDF loader reports every merged link, so that ``--format json`` output stays clean;
    2: stderr). Python's own streams are flushed first and untouched otherwise."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved: list[tuple[int, int]] = []
    try:
        for fd in streams:
            saved.append((fd, os.dup(fd)))
    except OSError:  # no such descriptor (an embedded interpreter): nothing to hide
        pass
    try:
        with open(os.devnull, "w") as devnull:
            for fd, _ in saved:
                os.dup2(devnull.fileno(), fd)
            yield
    finally:
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)


def connect(gui: bool = False) -> Any:
    """A new PyBullet client (``DIRECT`` unless ``gui``), gravity on, fixed 240 Hz step.

    Returns a ``pybullet_utils.bullet_client.BulletClient``: every call on it goes to this
    client, so several simulations (and a kinematic twin of a robot) can coexist.
    """
    pybullet = import_pybullet()
    from pybullet_utils.bullet_client import BulletClient

    if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        # PyBullet's GUI ends the whole process when there is no X server: check first.
        raise DisplayError("a window needs a display, and DISPLAY is not set; run headless")
    with native_output_silenced():
        client = BulletClient(connection_mode=pybullet.GUI if gui else pybullet.DIRECT)
    client.setGravity(0, 0, -9.81)
    client.setPhysicsEngineParameter(
        fixedTimeStep=TIMESTEP,
        numSubSteps=SUBSTEPS,
        deterministicOverlappingPairs=1,
        numSolverIterations=SOLVER_ITERATIONS,
    )
    return client
