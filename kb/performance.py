"""Keeping big lexicons fast: wall time by phase, and reading without the cyclic collector."""

from __future__ import annotations

import gc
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


@contextmanager
def paused_gc() -> Iterator[None]:
    """Run without the cyclic garbage collector, restoring its state afterwards.

    Reading and expanding build millions of small objects and no reference cycles; the
    collector would rescan them again and again (it doubles the time of a 100,000-word lexicon).
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            # What was built meanwhile goes straight to the oldest generation (freeze, then
            # unfreeze: two list splices); left young, the first collection after this would
            # scan every one of the millions of objects just made.
            gc.freeze()
            gc.unfreeze()
            gc.enable()
