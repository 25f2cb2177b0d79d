"""The errors ``sim`` raises on purpose; each says what to do about it.

``sim`` knows nothing of ``kb`` (DESIGN.md), so its errors have their own base class; the
``kb`` command turns them into a message and ``exit_code`` as it does its own.
"""

from __future__ import annotations


class SimError(Exception):
    """Base class of the simulator's errors; ``exit_code`` is the status the command exits with."""

    exit_code = 1


class UsageError(SimError):
    """The caller asked for something impossible: a bad scene, an unknown motor program."""

    exit_code = 2


class MissingPackageError(SimError):
    """An optional package the simulator needs is not installed."""

    def __init__(self, package: str, purpose: str) -> None:
        self.package = package
        super().__init__(f"{purpose} needs the {package!r} package: pip install {package}")


class SceneError(UsageError):
    """A scene file that cannot be read or describes an impossible scene (exit 2)."""

    def __init__(self, message: str, path: str | None = None, line: int | None = None) -> None:
        self.path = path
        self.line = line
        where = f"{path}:{line}: " if path and line else f"{path}: " if path else ""
        super().__init__(f"{where}{message}")


class UnknownMotorProgramError(UsageError):
    """A plan names a motor program that the embodiment does not have (exit 2)."""

    def __init__(self, name: str, known: tuple[str, ...]) -> None:
        self.name = name
        super().__init__(f"unknown motor program {name!r}; known: {', '.join(known)}")


class DisplayError(SimError):
    """PyBullet's window could not be opened (no display)."""
