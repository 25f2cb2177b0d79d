"""The errors ``sim`` raises on purpose; each says what to do about it."""

from __future__ import annotations

from kb.errors import KbError, UsageError


class SimError(KbError):
    """Base class of the simulator's errors."""


class MissingPackageError(SimError):
    """An optional package the simulator needs is not installed."""

    def __init__(self, package: str, purpose: str) -> None:
        self.package = package
        super().__init__(f"{purpose} needs the {package!r} package: pip install {package}")


class SceneError(SimError, UsageError):
    """A scene file that cannot be read or describes an impossible scene (exit 2)."""

    def __init__(self, message: str, path: str | None = None, line: int | None = None) -> None:
        self.path = path
        self.line = line
        where = f"{path}:{line}: " if path and line else f"{path}: " if path else ""
        super().__init__(f"{where}{message}")


class UnknownMotorProgramError(SimError, UsageError):
    """A plan names a motor program that the embodiment does not have (exit 2)."""

    def __init__(self, name: str, known: tuple[str, ...]) -> None:
        self.name = name
        super().__init__(f"unknown motor program {name!r}; known: {', '.join(known)}")


class DisplayError(SimError):
    """PyBullet's window could not be opened (no display)."""
