"""The 2011 network's training engine: one network per seed, all trained together by the
compiled update rule (``net.kernel``)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from net import kernel
from net.architecture import ACTIVE_THRESHOLD, END, Batch, Patterns, Probes
from net.config import TrainingConfig


class Networks(Batch):
    """The paper's network once per seed: localist input, a sigmoid hidden layer, sigmoid outputs.

    >>> nets = Networks([0, 1], n_inputs=3, n_outputs=2, config=TrainingConfig(hidden=4))
    >>> nets.activations(np.array([0, 2])).shape  # (seeds, words, outputs)
    (2, 2, 2)
    >>> sorted(nets.weights())
    ['hidden.bias', 'hidden.weight', 'output.bias', 'output.weight']
    """

    def __init__(
        self, seeds: Sequence[int], n_inputs: int, n_outputs: int, config: TrainingConfig
    ) -> None:
        super().__init__(seeds, config)
        n, h, r = len(self.seeds), config.hidden, config.init_range
        hidden_weight = np.empty((n, n_inputs, h))
        hidden_bias = np.empty((n, h))
        output_weight = np.empty((n, h, n_outputs))
        output_bias = np.empty((n, n_outputs))
        for k, rng in enumerate(self.inits):
            # Drawn in torch's layout (out_features, in_features), stored transposed.
            hidden_weight[k] = rng.uniform(-r, r, (h, n_inputs)).T
            hidden_bias[k] = rng.uniform(-r, r, h)
            output_weight[k] = rng.uniform(-r, r, (n_outputs, h)).T
            output_bias[k] = rng.uniform(-r, r, n_outputs)
        if not config.bias:  # drawn all the same, so the weights do not depend on the option
            hidden_bias[:] = 0.0
            output_bias[:] = 0.0
        self._lanes = kernel.lanes(n)
        """Networks a block (``kernel.WIDTHS``)."""
        weights = [
            blocked(w, self._lanes)
            for w in (hidden_weight, hidden_bias, output_weight, output_bias)
        ]
        self.state: kernel.State = (
            weights[0],
            np.zeros_like(weights[0]),
            np.zeros(weights[0].shape[:2] + weights[0].shape[3:], dtype=np.int64),
            weights[1],
            np.zeros_like(weights[1]),
            weights[2],
            np.zeros_like(weights[2]),
            weights[3],
            np.zeros_like(weights[3]),
        )
        self.clock = 0
        """Steps taken since the momentum last started from rest."""
        self._decay, self._reach = kernel.momentum_tables(config.momentum, config.iterations)
        self._blocked = BlockedArrays(self._lanes)
        """Targets in the kernel's layout."""

    def restart(self) -> None:
        """Let the momentum start from rest, as at the beginning of a level."""
        kernel.catch_up(self.state, self.clock, self.config.learning_rate, *self._tables)
        for velocity in self.state[1], self.state[4], self.state[6], self.state[8]:
            velocity[:] = 0.0
        self.state[2][:] = 0
        self.clock = 0
        self._blocked.clear()

    def train(
        self,
        patterns: Patterns,
        order: np.ndarray,
        probes: Probes | None = None,
        curves: np.ndarray | None = None,
    ) -> None:
        steps = order.shape[1]
        self._decay, self._reach = kernel.grown(
            self._tables, self.config.momentum, self.clock + steps
        )
        if probes is None or curves is None:
            probed = _NO_PROBES
            curves = np.empty((len(self), 0, 1))
        else:
            probed = self._kernel_probes(probes)
        cfg = self.config
        kernel.train(
            self.state,
            np.ascontiguousarray(patterns.inputs, dtype=np.int64),
            self._blocked(patterns.targets),
            np.ascontiguousarray(order, dtype=np.int64),
            self.clock,
            cfg.learning_rate,
            cfg.momentum,
            cfg.slope,
            cfg.bias,
            *self._tables,
            probed,
            curves,
        )
        self.clock += steps

    def probe(self, probes: Probes) -> np.ndarray:
        words, targets, groups, counts, _ = self._kernel_probes(probes)
        out = np.empty((len(self.state[0]), len(counts), self._lanes))
        kernel.probe(
            self.state,
            self.clock,
            self.config.learning_rate,
            self.config.slope,
            self._reach,
            words,
            targets,
            groups,
            counts,
            out,
        )
        return unblocked(out, len(self))

    def activations(self, words: np.ndarray) -> np.ndarray:
        """Every network's outputs for the localist inputs ``words``, learning off:
        shape (networks, words, outputs)."""
        words = np.ascontiguousarray(words, dtype=np.int64)
        blocks, n_outputs = len(self.state[0]), self.state[5].shape[2]
        out = np.empty((blocks, len(words), n_outputs, self._lanes))
        cfg = self.config
        kernel.activations(
            self.state, self.clock, cfg.learning_rate, cfg.slope, self._reach, words, out
        )
        return unblocked(out, len(self))

    def outputs(self, units: np.ndarray) -> np.ndarray:
        return self.activations(units)

    def generate(self, units: np.ndarray) -> np.ndarray:
        """The outputs above the readout threshold, in output order (what the robot runs)."""
        return active_in_order(self.activations(units), self.config.threshold)

    def weights(self) -> dict[str, np.ndarray]:
        """The current weights in torch's layout (``GroundedNet``'s state dict), one per seed."""
        # The closed form the kernel applies, rounded the same way (``_current_rows``).
        step = self.config.learning_rate * self._reach[self.clock - self.state[2]]
        hidden = self.state[0] - step[:, :, None] * self.state[1]
        return self._torch_layout(hidden, self.state[3], self.state[5], self.state[7])

    def hidden_codes(self) -> np.ndarray:
        """Every network's hidden activations for every input word, shape (networks, words,
        hidden)."""
        weights = self.weights()
        inputs = weights["hidden.weight"].transpose(0, 2, 1) + weights["hidden.bias"][:, None]
        return 1.0 / (1.0 + np.exp(-self.config.slope * inputs))

    def velocities(self) -> dict[str, np.ndarray]:
        """The current momentum buffers, laid out as ``weights``."""
        hidden = self._decay[self.clock - self.state[2]][:, :, None] * self.state[1]
        return self._torch_layout(hidden, self.state[4], self.state[6], self.state[8])

    def _torch_layout(self, *arrays: np.ndarray) -> dict[str, np.ndarray]:
        hidden, hidden_bias, output, output_bias = (unblocked(a, len(self)) for a in arrays)
        return {
            "hidden.weight": hidden.transpose(0, 2, 1).copy(),
            "hidden.bias": hidden_bias,
            "output.weight": output.transpose(0, 2, 1).copy(),
            "output.bias": output_bias,
        }

    def _kernel_probes(self, probes: Probes) -> kernel.Probes:
        counts = np.bincount(probes.groups, minlength=probes.n_groups).astype(np.float64)
        return (
            np.ascontiguousarray(probes.patterns.inputs, dtype=np.int64),
            self._blocked(probes.patterns.targets),
            np.ascontiguousarray(probes.groups, dtype=np.int64),
            counts,
            probes.every,
        )

    @property
    def _tables(self) -> tuple[np.ndarray, np.ndarray]:
        return self._decay, self._reach


_NO_PROBES: kernel.Probes = (
    np.zeros(0, dtype=np.int64),
    np.zeros((0, 0, 0, 1)),
    np.zeros(0, dtype=np.int64),
    np.ones(0),
    1 << 62,
)


def active_in_order(outputs: np.ndarray, threshold: float = ACTIVE_THRESHOLD) -> np.ndarray:
    """(..., units) activations to the indices of those above ``threshold``, in order, padded
    with ``END``.

    >>> active_in_order(np.array([[0.9, 0.1, 0.7], [0.2, 0.3, 0.1]])).tolist()
    [[0, 2], [-1, -1]]
    """
    n_units = outputs.shape[-1]
    active = outputs > threshold
    ordered = np.sort(np.where(active, np.arange(n_units), n_units), axis=-1)
    width = max(int(active.sum(axis=-1).max(initial=0)), 1)
    ordered = ordered[..., :width]
    return np.where(ordered == n_units, END, ordered)


def blocked(array: np.ndarray, lanes: int) -> np.ndarray:
    """(networks, ...) to the kernel's (blocks, ..., lanes), the last block padded with zeros.

    >>> blocked(np.arange(10.0)[:, None], 8).shape  # 10 networks in two blocks of 8 lanes
    (2, 1, 8)
    """
    padded = np.zeros((-(-len(array) // lanes) * lanes, *array.shape[1:]), dtype=array.dtype)
    padded[: len(array)] = array
    blocks = padded.reshape(-1, lanes, *array.shape[1:])
    return np.ascontiguousarray(np.moveaxis(blocks, 1, -1))


class BlockedArrays:
    """Arrays (networks, ...) in the kernel's layout (:func:`blocked`), each made once while
    the array it was made from is the one asked for (a level's patterns are trained on chunk
    after chunk); ``clear`` forgets them (a new level)."""

    def __init__(self, lanes: int) -> None:
        self.lanes = lanes
        self._made: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def __call__(self, array: np.ndarray, dtype: type = np.float64) -> np.ndarray:
        made = self._made.get(id(array))
        if made is None or made[0] is not array:
            made = (array, blocked(np.asarray(array, dtype=dtype), self.lanes))
            self._made[id(array)] = made
        return made[1]

    def clear(self) -> None:
        self._made.clear()


def unblocked(array: np.ndarray, n: int) -> np.ndarray:
    """The kernel's (blocks, ..., lanes) back to (networks, ...), the first ``n``.

    >>> x = np.random.default_rng(0).random((11, 2, 3))
    >>> bool((unblocked(blocked(x, 4), 11) == x).all())
    True
    """
    networks = np.moveaxis(array, -1, 1).reshape(-1, *array.shape[1:-1])
    return np.ascontiguousarray(networks[:n])
