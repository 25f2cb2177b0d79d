"""Training level by level: basic grounding, then grounding transfer to each higher level."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from kb.knowledge import KnowledgeBase, Level
from net import kernel
from net.config import TrainingConfig
from net.engine import Networks
from net.results import LevelResult, TrainingRun
from net.transfer import expected_primitives, level_patterns

CHUNK = 4096
"""Iterations run between two calls back to Python (progress, nothing else: the result does not
depend on it)."""

Progress = Callable[[int], None]
"""Told how many more iterations every network has done."""


@dataclass(frozen=True)
class Patterns:
    """Input units (patterns,) and, per network, targets (networks, patterns, primitives)."""

    inputs: np.ndarray
    targets: np.ndarray

    @staticmethod
    def join(parts: Sequence[Patterns]) -> Patterns:
        return Patterns(
            np.concatenate([part.inputs for part in parts]),
            np.concatenate([part.targets for part in parts], axis=1),
        )


def train(
    base: KnowledgeBase,
    config: TrainingConfig | None = None,
    seeds: Sequence[int] = (0,),
    progress: Progress | None = None,
) -> TrainingRun:
    """Train one network per seed through the curriculum ``base.levels``, level by level.

    BG trains each primitive on its own output unit. Each higher level first forwards its
    words' description words, learning off, and makes the targets of their outputs
    (``config.combine``; with ``steps`` each description word's output is a pattern of its
    own), then trains the words on them for ``config.iterations``; with ``config.rehearse`` the
    earlier levels' patterns are interleaved. The momentum starts from rest at each level.

    >>> import kb
    >>> base = kb.loads("primitives: {GRASP: grasp, STOP: stop}\\nwords: {KEEP: GRASP and STOP}")
    >>> run = train(base, TrainingConfig(iterations=2000), seeds=[0, 1])
    >>> [level.name for level in run.levels], run.levels[-1].final_rmse.shape
    (['BG', 'HG1'], (2,))
    >>> run.network(1).active_primitives("KEEP")
    ('GRASP', 'STOP')
    """
    config = config or TrainingConfig()
    words = base.names
    primitives = tuple(word.name for word in base.primitives)
    counts = [_pattern_count(base, level, config) for level in base.levels]
    longest = _presentations(config, sum(counts) if config.rehearse else max(counts))
    nets = Networks(seeds, len(words), len(primitives), config, steps=longest)
    learned: list[Patterns] = []
    expected: list[np.ndarray] = []  # per level: the output units its words should activate
    units: list[np.ndarray] = []  # per level: its words' input units
    results: list[LevelResult] = []
    for level in base.levels:
        nets.restart()
        made = level_patterns(
            base,
            level.words,
            None if level.index == 0 else nets.activations,
            config.combine,
            len(nets),
        )
        expected.append(expected_primitives(base, level.words))
        units.append(made.words)
        learned.append(Patterns(made.inputs, made.targets))
        training = Patterns.join(learned) if config.rehearse else learned[-1]
        total = _presentations(config, len(training.inputs))
        every = _presentations(config, len(training.inputs), config.record_every)
        probes = _probes(learned, every)
        iterations = np.arange(0, config.iterations + 1, config.record_every)
        curves = np.empty((len(nets), len(learned), len(iterations)))
        curves[:, :, 0] = nets.probe(probes)
        sweeps = nets.sweeps(len(training.inputs))
        for start in range(0, total, CHUNK):
            steps = min(CHUNK, total - start)
            nets.train(training.inputs, training.targets, sweeps.take(steps), probes, curves)
            if progress:
                progress(steps)
        outputs = nets.activations(made.words)
        results.append(
            LevelResult(
                level=level,
                patterns=len(made.inputs),
                iterations=iterations,
                curves=curves,
                retention=nets.probe(probes),
                exact=tuple(
                    _grounded_exactly(nets, part, should, config.threshold)
                    for part, should in zip(units, expected, strict=True)
                ),
                target_exact=((made.combined > config.threshold) == expected[-1]).all(axis=2),
                targets=made.combined,
                outputs=outputs,
                hidden=nets.hidden_codes(),
            )
        )
    return TrainingRun(
        config=config,
        seeds=nets.seeds,
        lexicon=base.lexicon,
        words=words,
        primitives=primitives,
        levels=tuple(results),
        weights=nets.weights(),
    )


def _pattern_count(base: KnowledgeBase, level: Level, config: TrainingConfig) -> int:
    """How many patterns ``level`` trains on: a word each, or a word per step with ``steps``."""
    if level.index == 0 or config.combine != "steps":
        return len(level.words)
    return sum(len(base[word].description) for word in level.words)


def _presentations(config: TrainingConfig, patterns: int, iterations: int | None = None) -> int:
    """How many patterns are presented in ``iterations`` (a whole level's by default)."""
    iterations = config.iterations if iterations is None else iterations
    return iterations * (patterns if config.iteration == "sweep" else 1)


def _probes(learned: Sequence[Patterns], every: int) -> kernel.Probes:
    """Every level learned so far as a probe group, against its own targets."""
    joined = Patterns.join(learned)
    groups = np.repeat(np.arange(len(learned)), [len(part.inputs) for part in learned])
    counts = np.array([len(part.inputs) for part in learned], dtype=np.float64)
    return (
        np.ascontiguousarray(joined.inputs, dtype=np.int64),
        np.ascontiguousarray(joined.targets, dtype=np.float64),
        groups.astype(np.int64),
        counts,
        every,
    )


def _grounded_exactly(
    nets: Networks, units: np.ndarray, expected: np.ndarray, threshold: float
) -> np.ndarray:
    """(networks, words): whether each word's active outputs are exactly its expansion's."""
    return ((nets.activations(units) > threshold) == expected).all(axis=2)
