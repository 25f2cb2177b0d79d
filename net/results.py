"""What a training run gives, for every seed at once: curves, final errors, retention, fidelity."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING

import numpy as np

from kb.knowledge import Level
from kb.model import Lexicon
from net.architecture import architecture
from net.config import TrainingConfig

if TYPE_CHECKING:
    from torch import nn


@dataclass(frozen=True)
class LevelResult:
    """One stage of the curriculum (BG, HG1, …), every seed of the run along the first axis.

    Errors are RMSEs over a level's patterns: the square root of the mean, over its words and
    all output units, of (output - target)^2, with the targets the level was trained on.
    """

    level: Level
    patterns: int
    """How many patterns this level's words make (one per word; one per step with ``steps``)."""
    iterations: np.ndarray
    """The iterations of this stage at which the curves are sampled (0 first)."""
    curves: np.ndarray
    """(seeds, levels so far, samples): RMSE of every level up to this one during this stage."""
    retention: np.ndarray
    """(seeds, levels so far): RMSE of every level up to this one at the end of this stage;
    the last column is this level's final RMSE."""
    exact: tuple[np.ndarray, ...]
    """For every level up to this one, (seeds, its words): whether what the network produces
    for the word at the end of this stage (``Batch.generate``) has exactly the primitives of
    the word's symbolic expansion (exact-set fidelity)."""
    exact_sequence: tuple[np.ndarray, ...]
    """As ``exact``, for the sequence: the same primitives in the same order, repeats included
    (exact-sequence fidelity; the 2011 network's sequence is its active outputs in output
    order)."""
    target_exact: np.ndarray
    """(seeds, words): whether the target each word was trained on stood for exactly its
    expansion's primitives (always so for BG; grounding transfer can blur it)."""
    target_exact_sequence: np.ndarray
    """(seeds, words): as ``target_exact``, for the sequence."""
    targets: np.ndarray
    """(seeds, words, ...): each word's target in the architecture's shape: (primitives,) for
    the 2011 network (with ``combine: steps``, the mean of its steps' targets), (steps,
    primitives + END) for the recurrent one."""
    outputs: np.ndarray
    """(seeds, words, ...): this level's words' outputs at the end of its stage, shaped as
    ``targets``."""
    hidden: np.ndarray
    """(seeds, every word of the lexicon, hidden units): each input word's hidden code at the
    end of this stage (its hidden activations; the recurrent network's at its first step)."""

    @property
    def name(self) -> str:
        return self.level.name

    @property
    def final_rmse(self) -> np.ndarray:
        """(seeds,): this level's RMSE at the end of its stage."""
        return self.retention[:, -1]

    @property
    def fidelity(self) -> np.ndarray:
        """(seeds, levels so far): the fraction of each level's words grounded exactly."""
        return np.stack([exact.mean(axis=1) for exact in self.exact], axis=1)

    @property
    def sequence_fidelity(self) -> np.ndarray:
        """(seeds, levels so far): the fraction of each level's words produced in exactly their
        expansion's sequence."""
        return np.stack([exact.mean(axis=1) for exact in self.exact_sequence], axis=1)

    def rmse_at(self, iteration: int) -> np.ndarray | None:
        """(seeds,): this level's RMSE at ``iteration`` of its stage, if it was sampled there."""
        found = np.flatnonzero(self.iterations == iteration)
        return self.curves[:, -1, found[0]] if len(found) else None


@dataclass(frozen=True)
class TrainingRun:
    """A lexicon's curriculum trained once per seed: the results and the final weights."""

    config: TrainingConfig
    seeds: tuple[int, ...]
    lexicon: Lexicon
    """The lexicon it was trained on (its ``content_hash`` identifies it)."""
    words: tuple[str, ...]
    """The input units."""
    primitives: tuple[str, ...]
    """The output units."""
    levels: tuple[LevelResult, ...]
    weights: dict[str, np.ndarray]
    """The architecture's state dicts, stacked: each array has the seeds along its first axis."""
    lengths: dict[str, int]
    """Every word's expansion length (primitives, repeats included), counted bottom-up."""

    @staticmethod
    def join(runs: Sequence[TrainingRun]) -> TrainingRun:
        """Runs of the same lexicon and config over different seeds as one run, their seeds
        in order (what one batch of all of them gives: seed k of a batch is seed k alone)."""
        first = runs[0]
        levels = []
        for parts in zip(*(run.levels for run in runs), strict=True):
            joined = {}
            for spec in fields(LevelResult):
                values = [getattr(part, spec.name) for part in parts]
                if spec.name in ("level", "patterns", "iterations"):
                    continue
                if isinstance(values[0], tuple):
                    joined[spec.name] = tuple(map(np.concatenate, zip(*values, strict=True)))
                else:
                    joined[spec.name] = np.concatenate(values)
            levels.append(replace(parts[0], **joined))
        return replace(
            first,
            seeds=tuple(seed for run in runs for seed in run.seeds),
            levels=tuple(levels),
            weights={
                name: np.concatenate([run.weights[name] for run in runs]) for name in first.weights
            },
        )

    def position(self, seed: int) -> int:
        """Where ``seed`` is along the first axis of every array."""
        if seed not in self.seeds:
            raise KeyError(f"seed {seed} is not in this run (seeds {list(self.seeds)})")
        return self.seeds.index(seed)

    def network(self, seed: int) -> nn.Module:
        """The trained network of ``seed``: a torch module of ``config.model``'s architecture
        (``GroundedNet`` for the 2011 network, ``RecurrentNet`` for the recurrent one)."""
        import torch

        k = self.position(seed)
        net = architecture(self.config.model).module(
            self.words,
            self.primitives,
            self.config,
            seed=seed,
            lexicon_hash=self.lexicon.content_hash,
        )
        net.load_state_dict(
            {name: torch.from_numpy(array[k]) for name, array in self.weights.items()}
        )
        return net
