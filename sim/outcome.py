"""What a motor program is and what it returns: a generator of motions, and an outcome
measured on the world."""

from __future__ import annotations

from collections.abc import Generator, Mapping
from dataclasses import dataclass, field

from sim.motion import Motion, MotionResult


@dataclass(frozen=True)
class Outcome:
    """Whether a program achieved its physical outcome, why (or why not), what was measured."""

    achieved: bool
    reason: str
    measured: Mapping[str, float] = field(default_factory=dict)


Program = Generator[Motion, MotionResult, Outcome]
"""A running motor program: yields motions, receives their results, returns the outcome."""


def perform(moves: list[Motion]) -> Generator[Motion, MotionResult, str | None]:
    """Run ``moves`` in turn; the reason of the first that fails, or None."""
    for move in moves:
        result = yield move
        if not result.done:
            return result.reason
    return None
