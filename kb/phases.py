"""Wall time by phase (parse, models, graph, checks) for ``kb validate --timings``."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from time import perf_counter


class Phases:
    """Seconds spent in each named phase, summed over every time the phase ran.

    >>> phases = Phases()
    >>> with phases("parse"):
    ...     pass
    >>> list(phases.seconds)
    ['parse']
    """

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}

    @contextmanager
    def __call__(self, name: str) -> Iterator[None]:
        start = perf_counter()
        try:
            yield
        finally:
            self.seconds[name] = self.seconds.get(name, 0.0) + perf_counter() - start
