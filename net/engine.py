"""The compiled networks' engine: one network per seed, all trained together by a compiled
update rule (``net.kernel`` for the 2011 network, ``net.recurrent_kernel`` for the recurrent
one), in the kernels' layout of blocks of SIMD lanes with lazy momentum on the input rows."""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Sequence

import numpy as np

from net import kernel
from net.architecture import ACTIVE_THRESHOLD, END, Batch, Patterns, Probes
from net.config import TrainingConfig


class Compiled(Batch):
    """A batch trained by a compiled kernel: its weights in blocks of ``lanes`` networks (the
    input rows first, with their stamps: ``net.kernel``'s lazy momentum), each weight beside its
    velocity, and the momentum's tables; what differs between architectures is the kernel
    called (``_train``) and the weights' shapes and names.

    ``shapes`` are the weights' shapes in torch's layout, by their names in the torch module,
    in the kernel's order: the input rows (hidden, inputs) first, then their bias. Each seed
    draws them uniformly in ``init_range``, in that order; a matrix is stored transposed.
    """

    def __init__(
        self,
        seeds: Sequence[int],
        config: TrainingConfig,
        shapes: dict[str, tuple[int, ...]],
        lanes: int,
    ) -> None:
        super().__init__(seeds, config)
        n, r = len(self.seeds), config.init_range
        weights = {name: np.empty((n, *shape[::-1])) for name, shape in shapes.items()}
        for k, rng in enumerate(self.inits):
            for name, shape in shapes.items():  # drawn in torch's layout, stored transposed
                weights[name][k] = rng.uniform(-r, r, shape).T
        if not config.bias:  # drawn all the same, so the weights do not depend on the option
            for name in shapes:
                if name.endswith(".bias"):
                    weights[name][:] = 0.0
        self._lanes = lanes
        """Networks a block."""
        self._names = tuple(shapes)
        rows, *rest = (blocked(w, lanes) for w in weights.values())
        stamp = np.zeros(rows.shape[:2] + rows.shape[3:], dtype=np.int64)
        state: list[np.ndarray] = [rows, np.zeros_like(rows), stamp]
        for array in rest:
            state += [array, np.zeros_like(array)]
        self.state: tuple[np.ndarray, ...] = tuple(state)
        """The kernel's arrays: input rows, velocity, stamp, then each weight and velocity."""
        self.clock = 0
        """Steps taken since the momentum last started from rest."""
        self._decay, self._reach = kernel.momentum_tables(config.momentum, config.iterations)
        self._blocked = BlockedArrays(lanes)
        """Targets (and lengths) in the kernel's layout."""

    def restart(self) -> None:
        """Let the momentum start from rest, as at the beginning of a level."""
        kernel.catch_up(self.state, self.clock, self.config.learning_rate, *self._tables)
        for velocity in (self.state[1], *self.state[4::2]):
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
            probes, curves = None, np.empty((len(self), 0, 1))
        self._train(patterns, np.ascontiguousarray(order, dtype=np.int64), probes, curves)
        self.clock += steps

    @abstractmethod
    def _train(
        self, patterns: Patterns, order: np.ndarray, probes: Probes | None, curves: np.ndarray
    ) -> None:
        """Call the kernel's ``train`` from ``self.clock`` (``probes`` None: no probing)."""

    def hidden_codes(self) -> np.ndarray:
        weights = self.weights()
        rows, bias = (weights[name] for name in self._names[:2])
        inputs = rows.transpose(0, 2, 1) + bias[:, None]
        return 1.0 / (1.0 + np.exp(-self.config.slope * inputs))

    def weights(self) -> dict[str, np.ndarray]:
        """The current weights in torch's layout (the architecture's state dict), one per seed."""
        # The closed form the kernel applies, rounded the same way (``_current_rows``).
        step = self.config.learning_rate * self._reach[self.clock - self.state[2]]
        rows = self.state[0] - step[:, :, None] * self.state[1]
        return self._torch_layout(rows, *self.state[3::2])

    def velocities(self) -> dict[str, np.ndarray]:
        """The current momentum buffers, laid out as ``weights``."""
        rows = self._decay[self.clock - self.state[2]][:, :, None] * self.state[1]
        return self._torch_layout(rows, *self.state[4::2])

    def _torch_layout(self, *arrays: np.ndarray) -> dict[str, np.ndarray]:
        out = {}
        for name, array in zip(self._names, arrays, strict=True):
            networks = unblocked(array, len(self))
            out[name] = networks.transpose(0, 2, 1).copy() if networks.ndim == 3 else networks
        return out

    @property
    def _tables(self) -> tuple[np.ndarray, np.ndarray]:
        return self._decay, self._reach


class Networks(Compiled):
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
        h = config.hidden
        shapes = {
            "hidden.weight": (h, n_inputs),
            "hidden.bias": (h,),
            "output.weight": (n_outputs, h),
            "output.bias": (n_outputs,),
        }
        super().__init__(seeds, config, shapes, kernel.lanes(len(seeds)))

    def _train(
        self, patterns: Patterns, order: np.ndarray, probes: Probes | None, curves: np.ndarray
    ) -> None:
        cfg = self.config
        kernel.train(
            self.state,
            np.ascontiguousarray(patterns.inputs, dtype=np.int64),
            self._blocked(patterns.targets),
            order,
            self.clock,
            cfg.learning_rate,
            cfg.momentum,
            cfg.slope,
            cfg.bias,
            *self._tables,
            _NO_PROBES if probes is None else self._kernel_probes(probes),
            curves,
        )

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

    def _kernel_probes(self, probes: Probes) -> kernel.Probes:
        counts = np.bincount(probes.groups, minlength=probes.n_groups).astype(np.float64)
        return (
            np.ascontiguousarray(probes.patterns.inputs, dtype=np.int64),
            self._blocked(probes.patterns.targets),
            np.ascontiguousarray(probes.groups, dtype=np.int64),
            counts,
            probes.every,
        )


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
