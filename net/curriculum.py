"""Training level by level: basic grounding, then grounding transfer to each higher level."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from kb.knowledge import KnowledgeBase, Level
from net import kernel
from net.config import TrainingConfig
from net.engine import Networks
from net.model import ACTIVE_THRESHOLD
from net.results import LevelResult, TrainingRun
from net.transfer import expected_primitives, ground_directly, transfer_targets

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
    words' description words, learning off, and combines their outputs into the targets
    (``config.combine``), then trains the words on them for ``config.iterations``; with
    ``config.rehearse`` the earlier levels' patterns are interleaved. The momentum starts from
    rest at each level.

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
    nets = Networks(seeds, len(words), len(primitives), config)
    learned: list[Patterns] = []
    expected: list[np.ndarray] = []  # per level: the output units its words should activate
    results: list[LevelResult] = []
    for level in base.levels:
        nets.restart()
        targets = _targets(base, level, nets)
        expected.append(expected_primitives(base, level.words))
        learned.append(Patterns(np.array([base.index(w) for w in level.words]), targets))
        training = Patterns.join(learned) if config.rehearse else learned[-1]
        probes = _probes(learned, config.record_every)
        iterations = np.arange(0, config.iterations + 1, config.record_every)
        curves = np.empty((len(nets), len(learned), len(iterations)))
        curves[:, :, 0] = nets.probe(probes)
        sweeps = nets.sweeps(len(training.inputs))
        for start in range(0, config.iterations, CHUNK):
            steps = min(CHUNK, config.iterations - start)
            nets.train(training.inputs, training.targets, sweeps.take(steps), probes, curves)
            if progress:
                progress(steps)
        results.append(
            LevelResult(
                level=level,
                iterations=iterations,
                curves=curves,
                retention=nets.probe(probes),
                exact=tuple(
                    _grounded_exactly(nets, part.inputs, should)
                    for part, should in zip(learned, expected, strict=True)
                ),
                target_exact=((targets > ACTIVE_THRESHOLD) == expected[-1]).all(axis=2),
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


def _targets(base: KnowledgeBase, level: Level, nets: Networks) -> np.ndarray:
    """(networks, words, primitives): direct grounding for BG, grounding transfer above."""
    if level.index == 0:
        direct = ground_directly(base, level.words)
        return np.ascontiguousarray(np.broadcast_to(direct, (len(nets), *direct.shape)))
    return transfer_targets(base, level.words, nets.activations, nets.config.combine)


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


def _grounded_exactly(nets: Networks, units: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """(networks, words): whether each word's active outputs are exactly its expansion's."""
    return ((nets.activations(units) > ACTIVE_THRESHOLD) == expected).all(axis=2)
