"""The recurrent grounding network (after Stramandinoli, Marocco & Cangelosi, Neural Networks 32,
2012) as an architecture: a *sequence* of primitives per word, one per step, closed by END.

A Jordan network (``net.recurrent_kernel``): the word's localist input is held over the steps,
the hidden layer also sees state units holding the primitives produced so far (the latest most
strongly), and step k's outputs name the k-th primitive of the word (the highest output unit;
END closes the sequence). In training the state units are fed the target sequence (teacher
forcing); running on its own, the network feeds them its own outputs.

Grounding transfer for sequences: a higher-order word's target is the network's own outputs
for its description words (learning off), each up to the step that closes it, joined in the
description's order, and closed by the last one's END step: GIVE's target is what the network
outputs for GRASP, then PUSH, then RELEASE, then RELEASE's END. Never ``kb expand``, which only
judges the result.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from kb.knowledge import KnowledgeBase, Level
from net import kernel, recurrent_kernel
from net.architecture import END, Architecture, Batch, LevelTargets, Patterns, Probes
from net.config import TrainingConfig
from net.engine import Compiled, unblocked
from net.errors import ConfigError
from net.fidelity import sequence_lengths

if TYPE_CHECKING:
    from numba.core.dispatcher import Dispatcher

    from net.recurrent_model import RecurrentNet


class Recurrent(Architecture):
    """A Jordan network of sigmoid units, one output per primitive and an END unit."""

    name = "recurrent"
    version = 1
    defaults: ClassVar[dict[str, object]] = {"hidden": 16, "learning_rate": 0.1, "rehearse": True}
    """Measured over seeds 0-7 of the paper's lexicon (docs/network.md): with the 2011
    network's 8 hidden units, learning rate 0.2 and no rehearsal, every earlier level is
    forgotten; with these, 98 % of the words' sequences are exact at the end."""
    ordered: ClassVar[bool] = True
    compile_seconds: ClassVar[float] = 9.0

    batch_sizes: ClassVar[tuple[int, ...]] = recurrent_kernel.WIDTHS

    def kernels(self, n_networks: int) -> tuple[Dispatcher, ...]:
        rk = recurrent_kernel
        return (rk.compiled_train(n_networks), rk.probe, rk.outputs, kernel.catch_up)

    def check(self, base: KnowledgeBase, config: TrainingConfig) -> None:
        """A word whose expansion is longer than ``config.max_length`` cannot be produced, and
        a description's sequences are joined, never combined."""
        if config.combine != "max":
            raise ConfigError(
                "settings",
                f"combine: {config.combine!r} is a reading of the 2011 network; the recurrent "
                "network joins the sequences of a description's words in order",
                "leave combine at its default with model 'recurrent'",
            )
        lengths = sequence_lengths(base)
        word = max(lengths, key=lengths.__getitem__, default=None)
        if word is not None and lengths[word] > config.max_length:
            raise ConfigError(
                "settings",
                f"max_length: the expansion of {word} is {lengths[word]} primitives long, "
                f"more than the maximum sequence length {config.max_length}",
                f"raise max_length to at least {lengths[word]}",
            )

    def initialise(
        self, seeds: Sequence[int], base: KnowledgeBase, config: TrainingConfig
    ) -> Sequences:
        steps = max(sequence_lengths(base).values(), default=0) + 1
        return Sequences(seeds, len(base.names), len(base.primitives), steps, config)

    def patterns(self, base: KnowledgeBase, level: Level, batch: Batch) -> LevelTargets:
        assert isinstance(batch, Sequences)
        units = np.array([base.index(word) for word in level.words], dtype=np.int64)
        if level.index == 0:
            outputs = [word.name for word in base.primitives]
            codes = np.array([[outputs.index(word)] for word in level.words], dtype=np.int64)
            targets, lengths = direct_sequences(codes, batch.n_outputs, batch.steps)
            targets = np.broadcast_to(targets, (len(batch), *targets.shape))
            lengths = np.broadcast_to(lengths, (len(batch), len(lengths)))
        else:
            described = [[base.index(used) for used in base[w].description] for w in level.words]
            targets, lengths = joined_sequences(described, batch.outputs, batch.steps)
        targets = np.ascontiguousarray(targets)
        lengths = np.ascontiguousarray(lengths)
        reads = read(targets, lengths)
        return LevelTargets(Patterns(units, targets, lengths), units, targets, reads)

    def module(
        self,
        words: Sequence[str],
        primitives: Sequence[str],
        config: TrainingConfig,
        *,
        seed: int | None = None,
        lexicon_hash: str | None = None,
    ) -> RecurrentNet:
        from net.recurrent_model import RecurrentNet

        return RecurrentNet(words, primitives, config, seed=seed, lexicon_hash=lexicon_hash)


class Sequences(Compiled):
    """The recurrent network once per seed.

    >>> nets = Sequences([0, 1], n_inputs=3, n_primitives=2, steps=4, config=TrainingConfig())
    >>> nets.outputs(np.array([0, 2])).shape  # (seeds, words, steps, primitives + END)
    (2, 2, 4, 3)
    >>> sorted(nets.weights())
    ['input.bias', 'input.weight', 'output.bias', 'output.weight', 'state.weight']
    """

    def __init__(
        self,
        seeds: Sequence[int],
        n_inputs: int,
        n_primitives: int,
        steps: int,
        config: TrainingConfig,
    ) -> None:
        h, o = config.hidden, n_primitives + 1
        self.n_outputs = o
        self.steps = steps
        """The longest sequence a network produces here, END included."""
        shapes = {
            "input.weight": (h, n_inputs),
            "input.bias": (h,),
            "state.weight": (h, o),
            "output.weight": (o, h),
            "output.bias": (o,),
        }
        super().__init__(seeds, config, shapes, recurrent_kernel.lanes(len(seeds)))

    def _train(
        self, patterns: Patterns, order: np.ndarray, probes: Probes | None, curves: np.ndarray
    ) -> None:
        assert patterns.lengths is not None
        cfg = self.config
        recurrent_kernel.train(
            self.state,
            np.ascontiguousarray(patterns.inputs, dtype=np.int64),
            self._blocked(patterns.targets),
            self._blocked(patterns.lengths, np.int64),
            order,
            self.clock,
            cfg.learning_rate,
            cfg.momentum,
            cfg.slope,
            cfg.memory,
            cfg.bias,
            *self._tables,
            self._kernel_probes(probes),
            curves,
        )

    def probe(self, probes: Probes) -> np.ndarray:
        out = np.empty((len(self.state[0]), probes.n_groups, self._lanes))
        cfg = self.config
        recurrent_kernel.probe(
            self.state,
            self.clock,
            cfg.learning_rate,
            cfg.slope,
            cfg.memory,
            self._reach,
            self._kernel_probes(probes),
            out,
        )
        return unblocked(out, len(self))

    def outputs(self, units: np.ndarray) -> np.ndarray:
        """Every network's outputs at every step for the input units, learning off: shape
        (networks, units, steps, primitives + END)."""
        units = np.ascontiguousarray(units, dtype=np.int64)
        out = np.empty((len(self.state[0]), len(units), self.steps, self.n_outputs, self._lanes))
        cfg = self.config
        recurrent_kernel.outputs(
            self.state,
            self.clock,
            cfg.learning_rate,
            cfg.slope,
            cfg.memory,
            self._reach,
            units,
            out,
        )
        return unblocked(out, len(self))

    def generate(self, units: np.ndarray) -> np.ndarray:
        outputs = self.outputs(units)
        return read(outputs, np.full(outputs.shape[:2], self.steps))

    def _kernel_probes(self, probes: Probes | None) -> recurrent_kernel.Probes:
        if probes is None:
            empty = np.zeros(0, dtype=np.int64)
            blocks = len(self.state[0])
            return (
                empty,
                np.zeros((blocks, 0, self.steps, self.n_outputs, self._lanes)),
                np.zeros((blocks, 0, self._lanes), dtype=np.int64),
                empty,
                0,
                1 << 62,
            )
        patterns = probes.patterns
        assert patterns.lengths is not None
        return (
            np.ascontiguousarray(patterns.inputs, dtype=np.int64),
            self._blocked(patterns.targets),
            self._blocked(patterns.lengths, np.int64),
            np.ascontiguousarray(probes.groups, dtype=np.int64),
            probes.n_groups,
            probes.every,
        )


def read(outputs: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """The primitive sequence outputs (..., steps, primitives + END) stand for: the highest
    unit at each step, up to the first step where it is END (or ``lengths`` steps), padded
    with ``END``; shape (..., steps).

    >>> steps = np.array([[[0.9, 0.1, 0.0], [0.2, 0.7, 0.1], [0.1, 0.0, 0.8], [0.9, 0.0, 0.0]]])
    >>> read(steps, np.array([4])).tolist()  # primitives 0 and 1, then END
    [[0, 1, -1, -1]]
    """
    end = outputs.shape[-1] - 1
    codes = outputs.argmax(axis=-1)
    step = np.arange(outputs.shape[-2])
    closed = np.cumsum(codes == end, axis=-1) > 0
    beyond = step >= np.asarray(lengths)[..., None]
    return np.where(closed | beyond, END, codes)


def direct_sequences(
    codes: np.ndarray, n_outputs: int, steps: int
) -> tuple[np.ndarray, np.ndarray]:
    """Targets (words, steps, outputs) and lengths (words,) of known sequences: each code's unit
    at its step, then END.

    >>> targets, lengths = direct_sequences(np.array([[1]]), 3, 3)
    >>> targets[0].tolist(), lengths.tolist()
    ([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]], [2])
    """
    targets = np.zeros((len(codes), steps, n_outputs))
    lengths = np.empty(len(codes), dtype=np.int64)
    for row, sequence in enumerate(codes):
        for t, code in enumerate(sequence):
            targets[row, t, code] = 1.0
        targets[row, len(sequence), n_outputs - 1] = 1.0
        lengths[row] = len(sequence) + 1
    return targets, lengths


def joined_sequences(
    described: Sequence[Sequence[int]],
    outputs_of: Callable[[np.ndarray], np.ndarray],
    steps: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Grounding transfer for sequences: targets (networks, words, steps, outputs) and lengths
    (networks, words), from the networks' own outputs for each description's words joined in
    order (``outputs_of`` maps input units to ``Sequences.outputs``).

    A description word's part is its outputs up to the step where it produces END; the last
    part keeps its END step, which closes the target. A word none of whose steps is END
    contributes every step and the target is closed by an exact END; a target longer than
    ``steps`` is cut there (and so produces no END, which fidelity shows).
    """
    units = sorted({unit for description in described for unit in description})
    stored = outputs_of(np.array(units, dtype=np.int64))  # (networks, units, steps, outputs)
    column = {unit: i for i, unit in enumerate(units)}
    n_nets, _, own_steps, n_outputs = stored.shape
    parts = read(stored, np.full(stored.shape[:2], own_steps)) != END
    produced = parts.sum(axis=2)  # (networks, units): steps before END
    targets = np.zeros((n_nets, len(described), steps, n_outputs))
    lengths = np.empty((n_nets, len(described)), dtype=np.int64)
    closing = np.zeros(n_outputs)
    closing[-1] = 1.0
    for n in range(n_nets):
        for row, description in enumerate(described):
            pieces = [stored[n, column[u], : produced[n, column[u]]] for u in description]
            last = column[description[-1]]
            end = produced[n, last]
            pieces.append(stored[n, last, end : end + 1] if end < own_steps else closing[None])
            joined = np.concatenate(pieces)[:steps]
            targets[n, row, : len(joined)] = joined
            lengths[n, row] = len(joined)
    return targets, lengths
