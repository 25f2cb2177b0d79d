"""A training run over many seeds reduced to what a reader compares: spreads and fractions."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from functools import cache

import numpy as np

import kb
from kb.knowledge import Level
from net.results import TrainingRun

CLAIM_ITERATION = 5000
CLAIM_RMSE = 0.02
"""The paper's claim for every stage: "after 5000 runs, the value of the error is already
smaller than 0.02" (Section IV.A)."""

PAPER_RMSE = {"BG": 0.005840, "HG1": 0.005620, "HG2": 0.005042}
"""The RMSE at the end of each stage, from the paper's Table I (one run, seed not given)."""


def paper_rmse(run: TrainingRun, level: str) -> float | None:
    """The paper's RMSE for ``level``, if ``run`` trained the paper's (shipped) lexicon."""
    if run.lexicon.content_hash != _shipped_hash():
        return None
    return PAPER_RMSE.get(level)


@cache
def _shipped_hash() -> str:
    return kb.load().content_hash


@dataclass(frozen=True)
class Spread:
    """A quantity over seeds: mean, sample standard deviation (None for one seed), quartiles."""

    mean: float
    sd: float | None
    median: float
    q1: float
    q3: float
    min: float
    max: float

    @classmethod
    def of(cls, values: np.ndarray) -> Spread:
        """The spread of ``values`` (one per seed).

        >>> Spread.of(np.array([1.0, 2.0, 3.0])).sd
        1.0
        """
        q1, median, q3 = np.quantile(values, [0.25, 0.5, 0.75])
        return cls(
            mean=float(values.mean()),
            sd=float(values.std(ddof=1)) if len(values) > 1 else None,
            median=float(median),
            q1=float(q1),
            q3=float(q3),
            min=float(values.min()),
            max=float(values.max()),
        )


def summarise(run: TrainingRun) -> dict[str, object]:
    """The run as JSON data: per level, the final RMSE over seeds, the fraction of seeds that
    meet the paper's claim, the first iteration below it, retention and fidelity."""
    levels = []
    for result in run.levels:
        earlier = [r.name for r in run.levels[: result.level.index + 1]]
        at_claim = result.rmse_at(CLAIM_ITERATION)
        own = result.curves[:, -1]
        below = own < CLAIM_RMSE
        first = np.where(below.any(axis=1), result.iterations[below.argmax(axis=1)], -1)
        levels.append(
            {
                "name": result.name,
                "words": list(result.level.words),
                "iterations": run.config.iterations,
                "learning_rate": run.config.learning_rate,
                "momentum": run.config.momentum,
                "final_rmse": asdict(Spread.of(result.final_rmse)),
                "paper_rmse": paper_rmse(run, result.name),
                "below_claim_at_claim_iteration": None
                if at_claim is None
                else float((at_claim < CLAIM_RMSE).mean()),
                "below_claim_at_end": float((result.final_rmse < CLAIM_RMSE).mean()),
                "first_iteration_below_claim": {
                    "median": float(np.median(first[first >= 0])) if (first >= 0).any() else None,
                    "never": int((first < 0).sum()),
                },
                "retention": {
                    name: asdict(Spread.of(result.retention[:, j]))
                    for j, name in enumerate(earlier)
                },
                "fidelity": {
                    name: float(result.fidelity[:, j].mean()) for j, name in enumerate(earlier)
                },
                "target_fidelity": float(result.target_exact.mean()),
                "words_not_grounded": _failures(result.exact, [r.level for r in run.levels]),
            }
        )
    return {
        "lexicon": {
            "name": run.lexicon.name,
            "content_hash": run.lexicon.content_hash,
            "files": [source.path for source in run.lexicon.sources],
        },
        "seeds": list(run.seeds),
        "config": run.config.model_dump(),
        "claim": {"iteration": CLAIM_ITERATION, "rmse": CLAIM_RMSE},
        "levels": levels,
    }


def _failures(exact: tuple[np.ndarray, ...], levels: Sequence[Level]) -> dict[str, float]:
    """Each word some seed does not ground exactly, with the fraction of seeds that fail it."""
    failing = {}
    for level, grounded in zip(levels, exact, strict=False):
        for i, word in enumerate(level.words):
            share = float(1.0 - grounded[:, i].mean())
            if share > 0:
                failing[word] = share
    return failing
