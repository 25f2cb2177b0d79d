"""Training level by level: basic grounding, then grounding transfer to each higher level, for
any architecture (``net.architecture``).

The one loop over the curriculum is ``through_levels``: every architecture runs through it,
each supplying a ``Curriculum`` (what differs: how a level's targets are made, how the
networks train on them, what is judged after). The 2011 and the recurrent networks' is
``Levels`` (their compiled batches, ``net.engine``); the dictionary network's is
``net.scale.Run`` (torch, with its control). Where a run stands is the number of levels done,
so a run kept after a level (``keep``) resumes from the next.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Protocol, TypeVar

import numpy as np

from kb.knowledge import KnowledgeBase
from net.architecture import Architecture, Batch, LevelTargets, Patterns, Probes, architecture
from net.config import TrainingConfig
from net.fidelity import Judge
from net.results import LevelResult, TrainingRun

CHUNK = 4096
"""Iterations run between two calls back to Python (progress, nothing else: the result does not
depend on it)."""

Progress = Callable[[int], None]
"""Told how many more iterations every network has done."""

Targets = TypeVar("Targets")
Told = Callable[[int, float], None]
"""Told after each level: its index and the seconds it took."""


class Curriculum(Protocol[Targets]):
    """What an architecture's training supplies to ``through_levels``, level by level."""

    def targets(self, index: int) -> Targets:
        """Level ``index``'s targets: direct grounding for BG (index 0), grounding transfer
        from the networks' own outputs (learning off) above; never the symbolic expansion."""
        ...

    def learn(self, index: int, targets: Targets) -> None:
        """Train the level on ``targets`` (the optimiser's momentum from rest)."""
        ...

    def judge(self, index: int, targets: Targets, seconds: float) -> None:
        """Record what the networks show after level ``index`` (and of the levels before it,
        to see what it undid); ``seconds`` is what its targets and training took."""
        ...


def through_levels(
    curriculum: Curriculum[Targets],
    levels: int,
    done: int = 0,
    told: Told | None = None,
    keep: Callable[[int], None] | None = None,
) -> None:
    """Train levels ``done`` … ``levels - 1`` in order: each level's targets, then training on
    them, then judging; then ``told`` is told, and ``keep`` (given the levels done) may keep
    the run, which ``done`` resumes."""
    for index in range(done, levels):
        started = time.perf_counter()
        made = curriculum.targets(index)
        curriculum.learn(index, made)
        curriculum.judge(index, made, time.perf_counter() - started)
        if told is not None:
            told(index, time.perf_counter() - started)
        if keep is not None and index + 1 < levels:
            keep(index + 1)


def train(
    base: KnowledgeBase,
    config: TrainingConfig | None = None,
    seeds: Sequence[int] = (0,),
    progress: Progress | None = None,
    workers: int = 1,
) -> TrainingRun:
    """Train one network per seed through the curriculum ``base.levels``, level by level, with
    the architecture ``config.model``.

    BG trains each primitive on its own output. Each higher level first forwards its words'
    description words, learning off, and makes the targets of their outputs (the 2011
    network: ``config.combine``, with ``steps`` each description word's output a pattern of
    its own; the recurrent one: their sequences joined in order), then trains the words on
    them for ``config.iterations``; with ``config.rehearse`` the earlier levels' patterns are
    interleaved. The momentum starts from rest at each level.

    >>> import kb
    >>> base = kb.loads("primitives: {GRASP: grasp, STOP: stop}\\nwords: {KEEP: GRASP and STOP}")
    >>> run = train(base, TrainingConfig(iterations=2000), seeds=[0, 1])
    >>> [level.name for level in run.levels], run.levels[-1].final_rmse.shape
    (['BG', 'HG1'], (2,))
    >>> run.network(1).generate("KEEP")
    ('GRASP', 'STOP')
    """
    config = config or TrainingConfig()
    if workers > 1 and len(seeds) > 1:
        return _in_processes(base, config, seeds, progress, workers)
    model = architecture(config.model)
    model.check(base, config)
    levels = Levels(base, model, model.initialise(seeds, base, config), progress)
    through_levels(levels, len(base.levels))
    batch = levels.batch
    return TrainingRun(
        config=config,
        seeds=batch.seeds,
        lexicon=base.lexicon,
        words=base.names,
        primitives=tuple(word.name for word in base.primitives),
        levels=tuple(levels.results),
        weights=batch.weights(),
        lengths=levels.fidelity.lengths,
    )


class Levels:
    """The curriculum of a compiled batch (the 2011 and the recurrent networks): targets from
    the architecture, online learning in chunks of ``CHUNK`` iterations (the RMSE of every
    level so far probed as it goes), and a ``LevelResult`` per level."""

    def __init__(
        self, base: KnowledgeBase, model: Architecture, batch: Batch, progress: Progress | None
    ) -> None:
        self.base, self.model, self.batch, self.progress = base, model, batch, progress
        self.fidelity = Judge(base)
        self.made: list[LevelTargets] = []
        self.results: list[LevelResult] = []
        self._curves: tuple[Probes, np.ndarray, np.ndarray] | None = None

    def targets(self, index: int) -> LevelTargets:
        """The momentum brought to rest first, then the architecture's patterns."""
        self.batch.restart()
        return self.model.patterns(self.base, self.base.levels[index], self.batch)

    def learn(self, index: int, targets: LevelTargets) -> None:
        """With ``config.rehearse`` the earlier levels' patterns are interleaved."""
        batch, config = self.batch, self.batch.config
        self.made.append(targets)
        learned = [part.patterns for part in self.made]
        training = Patterns.join(learned) if config.rehearse else targets.patterns
        total = _presentations(config, len(training.inputs))
        every = _presentations(config, len(training.inputs), config.record_every)
        probes = _probes(learned, every)
        iterations = np.arange(0, config.iterations + 1, config.record_every)
        curves = np.empty((len(batch), len(learned), len(iterations)))
        curves[:, :, 0] = batch.probe(probes)
        sweeps = batch.sweeps(len(training.inputs))
        for start in range(0, total, CHUNK):
            steps = min(CHUNK, total - start)
            batch.train(training, sweeps.take(steps), probes, curves)
            if self.progress:
                self.progress(steps)
        self._curves = (probes, iterations, curves)

    def judge(self, index: int, targets: LevelTargets, seconds: float) -> None:
        """Every level so far, judged again: what this one undid (``LevelResult.exact``)."""
        assert self._curves is not None
        probes, iterations, curves = self._curves
        batch, judge, level = self.batch, self.fidelity, self.base.levels[index]
        words = [self.base.levels[k].words for k in range(index + 1)]
        produced = [batch.generate(part.words) for part in self.made]
        pairs = list(zip(words, produced, strict=True))
        self.results.append(
            LevelResult(
                level=level,
                patterns=len(targets.patterns.inputs),
                iterations=iterations,
                curves=curves,
                retention=batch.probe(probes),
                exact=tuple(judge.exact_sets(w, p) for w, p in pairs),
                exact_sequence=tuple(judge.exact_sequences(w, p) for w, p in pairs),
                target_exact=judge.exact_sets(level.words, targets.reads),
                target_exact_sequence=judge.exact_sequences(level.words, targets.reads),
                targets=targets.targets,
                outputs=batch.outputs(targets.words),
                hidden=batch.hidden_codes(),
            )
        )


def _in_processes(
    base: KnowledgeBase,
    config: TrainingConfig,
    seeds: Sequence[int],
    progress: Progress | None,
    workers: int,
) -> TrainingRun:
    """``train`` with the seeds split among ``workers`` processes, joined in order: the same
    run, bit for bit, since no network depends on the others of its batch. Progress is told
    as each process finishes its share."""
    import os
    from concurrent.futures import ProcessPoolExecutor

    from groundwork.processes import die_with_parent

    shares = worker_shares(seeds, workers)
    total = len(base.levels) * config.iterations
    with ProcessPoolExecutor(
        len(shares), initializer=die_with_parent, initargs=(os.getpid(),)
    ) as pool:
        futures = [pool.submit(train, base, config, share) for share in shares]
        runs = []
        for future, share in zip(futures, shares, strict=True):
            runs.append(future.result())
            if progress:
                progress(round(total * len(share) / len(seeds)))
    return TrainingRun.join(runs)


def worker_shares(seeds: Sequence[int], workers: int) -> list[list[int]]:
    """The seeds each of ``workers`` processes trains, in order (one process: all of them).

    >>> worker_shares(range(5), 2)
    [[0, 1, 2], [3, 4]]
    """
    if workers <= 1 or len(seeds) <= 1:
        return [list(seeds)]
    return [list(map(int, share)) for share in np.array_split(list(seeds), workers) if len(share)]


def _presentations(config: TrainingConfig, patterns: int, iterations: int | None = None) -> int:
    """How many patterns are presented in ``iterations`` (a whole level's by default)."""
    iterations = config.iterations if iterations is None else iterations
    return iterations * (patterns if config.iteration == "sweep" else 1)


def _probes(learned: Sequence[Patterns], every: int) -> Probes:
    """Every level learned so far as a probe group, against its own targets."""
    groups = np.repeat(np.arange(len(learned)), [len(part.inputs) for part in learned])
    return Probes(Patterns.join(learned), groups.astype(np.int64), len(learned), every)
