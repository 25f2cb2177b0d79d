"""The update rule, compiled with numba: online backpropagation with momentum, many networks
at once.

Every network of a batch (one per seed) runs the same compiled code on its own arrays, one
network after the other, so what a network computes does not depend on the batch it is in:
seed k of a batch equals seed k run alone, bit for bit.

Arrays, for N networks, V input words, H hidden units and P output units (primitives):

- ``hidden_weight`` (N, V, H): row i holds the weights from input word i (torch's
  ``Linear.weight`` transposed, so a presented word's weights are contiguous);
  ``hidden_bias`` (N, H); ``output_weight`` (N, H, P), also transposed; ``output_bias`` (N, P);
- a velocity (momentum buffer) of the same shape for each;
- ``stamp`` (N, V): the step up to which each row of the hidden weights is brought.

Lazy momentum. A localist input gives a gradient to one row of the hidden weights only, yet
momentum keeps the other rows moving: after k steps without gradient a velocity v has become
m^k v and its weight has moved by -lr (m + m^2 + ... + m^k) v. A row is brought up to date
in that closed form only when its word is presented (or read), so a step costs the same for
14 words or 10,000. ``decay[k]`` is m^k and ``reach[k]`` is m + ... + m^k.

The step is torch's ``optim.SGD`` with momentum (no dampening, no Nesterov) on the loss
1/2 sum (y - t)^2: v <- m v + g, then w <- w - lr v.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from groundwork.jit import JIT

Array = np.ndarray
State = tuple[np.ndarray, ...]
"""The nine arrays of a batch: hidden weight, velocity, stamp, hidden bias, velocity, output
weight, velocity, output bias, velocity."""
Probes = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]
"""Words, targets, group of each pattern, patterns per group, and the steps between two probes."""


@njit(**JIT)
def _sigmoid(x: float, slope: float) -> float:
    return 1.0 / (1.0 + math.exp(-slope * x))


@njit(**JIT)
def _forward(
    row: Array,
    hidden_bias: Array,
    output_weight: Array,
    output_bias: Array,
    slope: float,
    hidden: Array,
    output: Array,
) -> None:
    """Hidden and output activations for a localist input whose hidden weights are ``row``."""
    n_hidden, n_out = output_weight.shape
    for a in range(n_hidden):
        hidden[a] = _sigmoid(row[a] + hidden_bias[a], slope)
    for o in range(n_out):
        output[o] = output_bias[o]
    for a in range(n_hidden):
        for o in range(n_out):
            output[o] += output_weight[a, o] * hidden[a]
    for o in range(n_out):
        output[o] = _sigmoid(output[o], slope)


@njit(**JIT)
def _current_row(
    weight: Array,
    velocity: Array,
    stamp: Array,
    word: int,
    clock: int,
    lr: float,
    reach: Array,
    row: Array,
) -> None:
    """Row ``word`` of the hidden weights as it is at step ``clock``, into ``row``; the state is
    left alone, so reading the network never changes how it trains."""
    step = lr * reach[clock - stamp[word]]
    for a in range(row.shape[0]):
        row[a] = weight[word, a] - step * velocity[word, a]


@njit(**JIT)
def _coast(weight: Array, velocity: Array, step: float, fade: float) -> None:
    """Steps without gradient, in closed form: ``step`` is lr (m + ... + m^k), ``fade`` m^k."""
    for a in range(weight.shape[0]):
        weight[a] -= step * velocity[a]
        velocity[a] *= fade


@njit(**JIT)
def _probe(
    net: int,
    state: State,
    clock: int,
    lr: float,
    slope: float,
    reach: Array,
    words: Array,
    targets: Array,
    groups: Array,
    counts: Array,
    out: Array,
) -> None:
    """RMSE of each group of patterns for network ``net`` at step ``clock``, into ``out``."""
    hw, hv, stamp, hb, _, ow, _, ob, _ = state
    n_hidden, n_out = ow.shape[1], ow.shape[2]
    row = np.empty(n_hidden)
    hidden = np.empty(n_hidden)
    output = np.empty(n_out)
    out[:] = 0.0
    for e in range(words.shape[0]):
        _current_row(hw[net], hv[net], stamp[net], words[e], clock, lr, reach, row)
        _forward(row, hb[net], ow[net], ob[net], slope, hidden, output)
        for o in range(n_out):
            error = output[o] - targets[net, e, o]
            out[groups[e]] += error * error
    for g in range(out.shape[0]):
        out[g] = math.sqrt(out[g] / (counts[g] * n_out))


@njit(**JIT)
def train(
    state: State,
    inputs: Array,
    targets: Array,
    order: Array,
    clock: int,
    lr: float,
    momentum: float,
    slope: float,
    bias: bool,
    decay: Array,
    reach: Array,
    probes: Probes,
    curves: Array,
) -> None:
    """Run ``order.shape[1]`` steps of every network, from step ``clock``; the biases learn
    only if ``bias`` (otherwise they stay as they are, zero for a network without them).

    ``state`` is the nine arrays (weights and velocities, as in the module docstring);
    network n presents pattern p = ``order[n, j]`` at step ``clock + j``: the word
    ``inputs[p]`` with the target ``targets[n, p]``. ``probes`` is (words, targets, groups,
    counts, every): when the steps done reach a multiple s of ``every``, the RMSE of each
    group of probe patterns goes into ``curves[n, :, s // every]``.
    """
    hw, hv, stamp, hb, hbv, ow, ov, ob, obv = state
    probe_words, probe_targets, probe_groups, probe_counts, every = probes
    n_nets, n_hidden, n_out = hw.shape[0], hw.shape[2], ow.shape[2]
    hidden = np.empty(n_hidden)
    output = np.empty(n_out)
    delta_out = np.empty(n_out)
    delta_hidden = np.empty(n_hidden)
    for n in range(n_nets):
        w1, v1, st, b1, u1 = hw[n], hv[n], stamp[n], hb[n], hbv[n]
        w2, v2, b2, u2 = ow[n], ov[n], ob[n], obv[n]
        countdown = every - clock % every  # steps to the next probe
        for j in range(order.shape[1]):
            step = clock + j
            pattern = order[n, j]
            word = inputs[pattern]
            lag = step - st[word]
            if lag > 0:
                _coast(w1[word], v1[word], lr * reach[lag], decay[lag])
            _forward(w1[word], b1, w2, b2, slope, hidden, output)
            # Deltas of 1/2 sum (y - t)^2 through sigmoids of slope lambda: f' = lambda y (1 - y).
            for o in range(n_out):
                y = output[o]
                delta_out[o] = (y - targets[n, pattern, o]) * slope * y * (1.0 - y)
            for a in range(n_hidden):
                back = 0.0
                for o in range(n_out):
                    back += w2[a, o] * delta_out[o]
                delta_hidden[a] = back * slope * hidden[a] * (1.0 - hidden[a])
            for a in range(n_hidden):
                for o in range(n_out):
                    v = momentum * v2[a, o] + hidden[a] * delta_out[o]
                    v2[a, o] = v
                    w2[a, o] -= lr * v
            if bias:
                for o in range(n_out):
                    v = momentum * u2[o] + delta_out[o]
                    u2[o] = v
                    b2[o] -= lr * v
                for a in range(n_hidden):
                    v = momentum * u1[a] + delta_hidden[a]
                    u1[a] = v
                    b1[a] -= lr * v
            for a in range(n_hidden):
                v = momentum * v1[word, a] + delta_hidden[a]
                v1[word, a] = v
                w1[word, a] -= lr * v
            st[word] = step + 1
            countdown -= 1
            if countdown == 0:
                countdown = every
                _probe(
                    n, state, step + 1, lr, slope, reach,
                    probe_words, probe_targets, probe_groups, probe_counts,
                    curves[n, :, (step + 1) // every],
                )  # fmt: skip


@njit(**JIT)
def probe(
    state: State,
    clock: int,
    lr: float,
    slope: float,
    reach: Array,
    words: Array,
    targets: Array,
    groups: Array,
    counts: Array,
    out: Array,
) -> None:
    """``out[n, g]``: the RMSE of group g of the patterns (word, target) for network n."""
    for n in range(out.shape[0]):
        _probe(n, state, clock, lr, slope, reach, words, targets, groups, counts, out[n])


@njit(**JIT)
def activations(
    state: State, clock: int, lr: float, slope: float, reach: Array, words: Array, out: Array
) -> None:
    """``out[n, m]``: network n's output for the localist input ``words[m]``, learning off."""
    hw, hv, stamp, hb, _, ow, _, ob, _ = state
    n_hidden = hw.shape[2]
    row = np.empty(n_hidden)
    hidden = np.empty(n_hidden)
    for n in range(out.shape[0]):
        for m in range(words.shape[0]):
            _current_row(hw[n], hv[n], stamp[n], words[m], clock, lr, reach, row)
            _forward(row, hb[n], ow[n], ob[n], slope, hidden, out[n, m])


@njit(**JIT)
def catch_up(state: State, clock: int, lr: float, decay: Array, reach: Array) -> None:
    """Bring every row of every network's hidden weights up to step ``clock``."""
    hw, hv, stamp = state[0], state[1], state[2]
    for n in range(hw.shape[0]):
        for word in range(hw.shape[1]):
            lag = clock - stamp[n, word]
            if lag > 0:
                _coast(hw[n, word], hv[n, word], lr * reach[lag], decay[lag])
                stamp[n, word] = clock


def momentum_tables(momentum: float, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """``decay[k]`` = m^k and ``reach[k]`` = m + m^2 + ... + m^k for k = 0 … steps.

    Both are running products and sums, so an entry does not depend on how long the table is
    (``grown`` extends one without changing what it holds). Powers below the smallest normal
    float are set to 0: a velocity that small is gone, and subnormal numbers would slow every
    step that touches them.

    >>> decay, reach = momentum_tables(0.5, 3)
    >>> decay.tolist(), reach.tolist()
    ([1.0, 0.5, 0.25, 0.125], [0.0, 0.5, 0.75, 0.875])
    """
    decay = np.concatenate(([1.0], np.cumprod(np.full(steps, np.float64(momentum)))))
    decay[decay < np.finfo(np.float64).tiny] = 0.0
    reach = np.concatenate(([0.0], np.cumsum(decay[1:])))
    return decay, reach


def grown(
    tables: tuple[np.ndarray, np.ndarray], momentum: float, steps: int
) -> tuple[np.ndarray, np.ndarray]:
    """``tables`` if they reach ``steps``, else tables twice as long (the same entries)."""
    if steps < len(tables[0]):
        return tables
    return momentum_tables(momentum, 2 * steps)
