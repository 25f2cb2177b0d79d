"""The training engine: one network per seed, all trained together by the compiled update rule.

Each seed gets its own random streams (``numpy.random.SeedSequence(seed).spawn(2)``): one for
the initial weights, one for the order of presentation. Nothing a network draws or computes
depends on the other networks of the batch.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from net import kernel
from net.config import TrainingConfig
from net.presentation import Sweeps


class Networks:
    """The paper's network once per seed: localist input, a sigmoid hidden layer, sigmoid outputs.

    >>> nets = Networks([0, 1], n_inputs=3, n_outputs=2, config=TrainingConfig(hidden=4))
    >>> nets.activations(np.array([0, 2])).shape  # (seeds, words, outputs)
    (2, 2, 2)
    >>> sorted(nets.weights())
    ['hidden.bias', 'hidden.weight', 'output.bias', 'output.weight']
    """

    def __init__(
        self,
        seeds: Sequence[int],
        n_inputs: int,
        n_outputs: int,
        config: TrainingConfig,
        steps: int | None = None,
    ) -> None:
        """``steps``: the most presentations a level will take (``config.iterations`` if None)."""
        self.seeds = tuple(seeds)
        self.config = config
        n, h, r = len(self.seeds), config.hidden, config.init_range
        streams = [np.random.SeedSequence(seed).spawn(2) for seed in self.seeds]
        hidden_weight = np.empty((n, n_inputs, h))
        hidden_bias = np.empty((n, h))
        output_weight = np.empty((n, h, n_outputs))
        output_bias = np.empty((n, n_outputs))
        for k, (init, _) in enumerate(streams):
            rng = np.random.default_rng(init)
            # Drawn in torch's layout (out_features, in_features), stored transposed.
            hidden_weight[k] = rng.uniform(-r, r, (h, n_inputs)).T
            hidden_bias[k] = rng.uniform(-r, r, h)
            output_weight[k] = rng.uniform(-r, r, (n_outputs, h)).T
            output_bias[k] = rng.uniform(-r, r, n_outputs)
        if not config.bias:  # drawn all the same, so the weights do not depend on the option
            hidden_bias[:] = 0.0
            output_bias[:] = 0.0
        self.orders = [np.random.default_rng(order) for _, order in streams]
        """Each network's generator for the order of presentation."""
        self.state: kernel.State = (
            hidden_weight,
            np.zeros_like(hidden_weight),
            np.zeros((n, n_inputs), dtype=np.int64),
            hidden_bias,
            np.zeros_like(hidden_bias),
            output_weight,
            np.zeros_like(output_weight),
            output_bias,
            np.zeros_like(output_bias),
        )
        self.clock = 0
        """Steps taken since the momentum last started from rest."""
        self._decay, self._reach = kernel.momentum_tables(
            config.momentum, config.iterations if steps is None else steps
        )

    def __len__(self) -> int:
        return len(self.seeds)

    def restart(self) -> None:
        """Let the momentum start from rest, as at the beginning of a level."""
        kernel.catch_up(self.state, self.clock, self.config.learning_rate, *self._tables)
        for velocity in self.state[1], self.state[4], self.state[6], self.state[8]:
            velocity[:] = 0.0
        self.state[2][:] = 0
        self.clock = 0

    def train(
        self,
        inputs: np.ndarray,
        targets: np.ndarray,
        order: np.ndarray,
        probes: kernel.Probes | None = None,
        curves: np.ndarray | None = None,
    ) -> None:
        """Present ``order[n, j]`` (an index into ``inputs`` and ``targets[n]``) to network n at
        step j, learning after every pattern; probe the RMSE into ``curves`` on the way."""
        steps = order.shape[1]
        assert self.clock + steps < len(self._decay), "a level is at most the steps given"
        if probes is None or curves is None:
            probes = _NO_PROBES
            curves = np.empty((len(self), 0, 1))
        cfg = self.config
        kernel.train(
            self.state,
            np.ascontiguousarray(inputs, dtype=np.int64),
            np.ascontiguousarray(targets, dtype=np.float64),
            np.ascontiguousarray(order, dtype=np.int64),
            self.clock,
            cfg.learning_rate,
            cfg.momentum,
            cfg.slope,
            cfg.bias,
            *self._tables,
            probes,
            curves,
        )
        self.clock += steps

    def probe(self, probes: kernel.Probes) -> np.ndarray:
        """The RMSE of each group of probe patterns, shape (networks, groups)."""
        words, targets, groups, counts, _ = probes
        out = np.empty((len(self), len(counts)))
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
        return out

    def activations(self, words: np.ndarray) -> np.ndarray:
        """Every network's outputs for the localist inputs ``words``, learning off:
        shape (networks, words, outputs)."""
        words = np.ascontiguousarray(words, dtype=np.int64)
        out = np.empty((len(self), len(words), self.state[5].shape[2]))
        cfg = self.config
        kernel.activations(
            self.state, self.clock, cfg.learning_rate, cfg.slope, self._reach, words, out
        )
        return out

    def weights(self) -> dict[str, np.ndarray]:
        """The current weights in torch's layout (``GroundedNet``'s state dict), one per seed."""
        # The closed form the kernel applies, rounded the same way (``_current_row``).
        step = self.config.learning_rate * self._reach[self.clock - self.state[2]]
        hidden = self.state[0] - step[..., None] * self.state[1]
        return {
            "hidden.weight": hidden.transpose(0, 2, 1).copy(),
            "hidden.bias": self.state[3].copy(),
            "output.weight": self.state[5].transpose(0, 2, 1).copy(),
            "output.bias": self.state[7].copy(),
        }

    def hidden_codes(self) -> np.ndarray:
        """Every network's hidden activations for every input word, shape (networks, words,
        hidden)."""
        weights = self.weights()
        inputs = weights["hidden.weight"].transpose(0, 2, 1) + weights["hidden.bias"][:, None]
        return 1.0 / (1.0 + np.exp(-self.config.slope * inputs))

    def velocities(self) -> dict[str, np.ndarray]:
        """The current momentum buffers, laid out as ``weights``."""
        hidden = self._decay[self.clock - self.state[2]][..., None] * self.state[1]
        return {
            "hidden.weight": hidden.transpose(0, 2, 1).copy(),
            "hidden.bias": self.state[4].copy(),
            "output.weight": self.state[6].transpose(0, 2, 1).copy(),
            "output.bias": self.state[8].copy(),
        }

    def sweeps(self, n_patterns: int) -> Sweeps:
        """A new order of presentation over ``n_patterns`` patterns, from each seed's stream."""
        return Sweeps(self.config.presentation, self.orders, n_patterns)

    @property
    def _tables(self) -> tuple[np.ndarray, np.ndarray]:
        return self._decay, self._reach


_NO_PROBES: kernel.Probes = (
    np.zeros(0, dtype=np.int64),
    np.zeros((0, 0, 0)),
    np.zeros(0, dtype=np.int64),
    np.ones(0),
    1 << 62,
)
