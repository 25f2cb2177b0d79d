"""The readings workflow: train a grid of readings of the paper over many seeds and judge each
by the paper's three claims (``net.readings``), stuck seeds and restarts counted.

>>> import kb
>>> from net.readings import grid
>>> report = replicate_readings(kb.load(), grid({"union": {}}), range(2), iterations=6000)
>>> [row.verdict.reading.title for row in report.rows]
['no re-presentation, union targets, iterations 6000']
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from kb.knowledge import KnowledgeBase
from net.curriculum import Progress
from net.readings import TABLE_FACTOR, Reading, Verdict, group_by_training, judge
from net.stuck import Restarted, train_restarting


@dataclass(frozen=True)
class ReadingRow:
    """One reading's verdict, the same on every seed's first attempt, the restarts of its
    training run, and how long that run took (shared by the readings of one training run)."""

    verdict: Verdict
    first_attempt: Verdict
    """The verdict on every seed's first attempt (the per-attempt rates; the verdict itself
    when nothing was restarted)."""
    restarted: Restarted
    seconds: float

    def as_dict(self) -> dict[str, object]:
        first = self.first_attempt.as_dict()
        return {
            **self.verdict.as_dict(),
            "first_attempt": {key: first[key] for key in
                              ("claims", "all_three", "each_stage_learned_at_its_end")},
            "restarts": self.restarted.as_dict(),
            "seconds": round(self.seconds, 3),
        }


@dataclass(frozen=True)
class ReadingsReport:
    """A grid of readings judged over the same seeds."""

    lexicon: str
    seeds: tuple[int, ...]
    rows: tuple[ReadingRow, ...]
    seconds: float

    @property
    def consistent(self) -> tuple[str, ...]:
        """The readings consistent with everything the paper reports."""
        return tuple(row.verdict.reading.name for row in self.rows if row.verdict.consistent)

    @property
    def restarts(self) -> int:
        """Restarts over all training runs (readings that share a run share its restarts)."""
        runs = {id(row.restarted): row.restarted for row in self.rows}
        return sum(len(restarted.restarts) for restarted in runs.values())

    def as_dict(self) -> dict[str, object]:
        return {
            "lexicon": self.lexicon,
            "restarts": self.restarts,
            "seeds": len(self.seeds),
            "first_seed": self.seeds[0] if self.seeds else None,
            "consistent": list(self.consistent),
            "readings": [row.as_dict() for row in self.rows],
            "seconds": round(self.seconds, 3),
        }


Started = Callable[[Reading, int], Progress | None]
"""Told that the training run of a reading starts, with how many iterations each network will
run (at most: restarts add more); returns the progress callback for that run."""


def planned_iterations(base: KnowledgeBase, reading: Reading) -> int:
    """How many patterns each network is presented in the reading's curriculum (restarts aside)."""
    config = reading.config
    if config.iteration == "presentation":
        return config.iterations * len(base.levels)
    sizes = [
        len(level.words)
        if level.index == 0 or config.combine != "steps"
        else sum(len(base[word].description) for word in level.words)
        for level in base.levels
    ]
    learned = [sum(sizes[: i + 1]) if config.rehearse else size for i, size in enumerate(sizes)]
    return config.iterations * sum(learned)


def replicate_readings(
    base: KnowledgeBase,
    readings: Sequence[Reading],
    seeds: Sequence[int],
    *,
    restarts: int = 0,
    iterations: int | None = None,
    started: Started | None = None,
    table_factor: float = TABLE_FACTOR,
) -> ReadingsReport:
    """Judge every reading over ``seeds``: one training run per group of readings that train
    alike, stuck seeds restarted up to ``restarts`` times each (every restart counted).
    ``iterations`` overrides every reading's iterations per level (for quick looks); the Table
    I claim holds within ``table_factor``."""
    if iterations is not None:
        readings = [
            Reading(r.name, r.config.model_copy(update={"iterations": iterations}))
            for r in readings
        ]
    began = time.perf_counter()
    done: dict[str, ReadingRow] = {}
    for group in group_by_training(readings).values():
        first = group[0]
        progress = started(first, planned_iterations(base, first)) if started else None
        clock = time.perf_counter()
        restarted = train_restarting(base, first.config, seeds, restarts, progress)
        seconds = time.perf_counter() - clock
        for reading in group:
            verdict = judge(base, reading, restarted.run, table_factor)
            first_attempt = (judge(base, reading, restarted.first, table_factor)
                             if restarted.restarts else verdict)  # fmt: skip
            done[reading.name] = ReadingRow(verdict, first_attempt, restarted, seconds)
    rows = tuple(done[reading.name] for reading in readings)
    return ReadingsReport(
        base.lexicon.name or "lexicon", tuple(seeds), rows, time.perf_counter() - began
    )
