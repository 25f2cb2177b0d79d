"""The recurrent network's update rule, compiled with numba: backpropagation through time with
momentum, one sequence a step, many networks at once.

A Jordan network (Jordan 1986). At step t the hidden layer sees the word's localist input
(held over every step) and the state units, which hold the primitives of the sequence so far,
the latest most strongly:

    s_0 = 0,    s_t = memory s_{t-1} + f_{t-1}
    h_t = sigmoid(slope (W_in[word] + b_h + W_state^T s_t))
    y_t = sigmoid(slope (W_out^T h_t + b_out))

with one output per primitive and a last one, END. ``f`` is what is fed back: in training
the target of the step before (teacher forcing), when the network runs on its own its own
output of the step before. A pattern is a word and a target sequence of ``length`` steps; its
loss is 1/2 sum_t sum_o (y_t,o - target_t,o)^2 over those steps, and the update after it is
torch's ``optim.SGD`` with momentum on that loss (v <- m v + g, w <- w - lr v), the gradient
that of the network unrolled over the ``length`` steps (backpropagation through time; with
the targets fed back, no error flows from a step to an earlier one, so it is the sum of each
step's gradient).

Arrays, for N networks, V input words, H hidden units and O outputs (primitives + END), each
with a velocity of the same shape, as in ``net.kernel`` (stored transposed from torch, so a
presented word's input weights are contiguous; the input rows keep the same lazy momentum):
``input_weight`` (N, V, H), its ``stamp`` (N, V), ``hidden_bias`` (N, H), ``state_weight``
(N, O, H) (row o: from state unit o), ``output_weight`` (N, H, O), ``output_bias`` (N, O).

Every network runs the same code on its own arrays, one after the other: seed k of a batch
equals seed k alone, bit for bit. (The 2011 network's kernel, ``net.kernel``, lays its
networks side by side in SIMD lanes instead.)
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from groundwork.jit import JIT

Array = np.ndarray
State = tuple[np.ndarray, ...]
"""The eleven arrays of a batch: input weight, velocity, stamp, hidden bias, velocity, state
weight, velocity, output weight, velocity, output bias, velocity."""
Probes = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, int]
"""Words, targets, lengths, group of each pattern, number of groups, steps between probes."""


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
def catch_up(state: State, clock: int, lr: float, decay: Array, reach: Array) -> None:
    """Bring every row of every network's hidden weights up to step ``clock``."""
    hw, hv, stamp = state[0], state[1], state[2]
    for n in range(hw.shape[0]):
        for word in range(hw.shape[1]):
            lag = clock - stamp[n, word]
            if lag > 0:
                _coast(hw[n, word], hv[n, word], lr * reach[lag], decay[lag])
                stamp[n, word] = clock


@njit(**JIT)
def _forward(
    net: int,
    state: State,
    row: Array,
    slope: float,
    memory: float,
    steps: int,
    fed: Array,
    units: Array,
    hidden: Array,
    output: Array,
) -> None:
    """State units (steps, O), hidden (steps, H) and output (steps, O) activations of network
    ``net`` for a word whose input weights are ``row``; ``fed`` (steps, O) is what the state
    units take in (``output`` itself to run on its own)."""
    hb, sw, ow, ob = state[3][net], state[5][net], state[7][net], state[9][net]
    n_hidden, n_out = ow.shape
    for t in range(steps):
        for o in range(n_out):
            units[t, o] = memory * units[t - 1, o] + fed[t - 1, o] if t > 0 else 0.0
        for j in range(n_hidden):
            total = row[j] + hb[j]
            if t > 0:
                for o in range(n_out):
                    total += sw[o, j] * units[t, o]
            hidden[t, j] = 1.0 / (1.0 + math.exp(-slope * total))
        for o in range(n_out):
            total = ob[o]
            for j in range(n_hidden):
                total += ow[j, o] * hidden[t, j]
            output[t, o] = 1.0 / (1.0 + math.exp(-slope * total))


@njit(**JIT)
def _momentum(weight: Array, velocity: Array, grad: Array, lr: float, momentum: float) -> None:
    """v <- m v + g, w <- w - lr v, element by element (any shape, flattened)."""
    w, v, g = weight.ravel(), velocity.ravel(), grad.ravel()
    for a in range(w.shape[0]):
        step = momentum * v[a] + g[a]
        v[a] = step
        w[a] -= lr * step


@njit(**JIT)
def _probe(
    net: int,
    state: State,
    clock: int,
    lr: float,
    slope: float,
    memory: float,
    reach: Array,
    probes: Probes,
    out: Array,
) -> None:
    """RMSE of each group of probe patterns for network ``net`` at step ``clock``, into ``out``:
    over every step of every target and every output unit, fed as in training."""
    words, targets, lengths, groups, _, _ = probes
    n_hidden, n_out = state[7].shape[1], state[7].shape[2]
    steps = targets.shape[2]
    row = np.empty(n_hidden)
    units = np.empty((steps, n_out))
    hidden = np.empty((steps, n_hidden))
    output = np.empty((steps, n_out))
    counts = np.zeros(out.shape[0])
    out[:] = 0.0
    for e in range(words.shape[0]):
        length = lengths[net, e]
        _current_row(state[0][net], state[1][net], state[2][net], words[e], clock, lr, reach, row)
        target = targets[net, e]
        _forward(net, state, row, slope, memory, length, target, units, hidden, output)
        for t in range(length):
            for o in range(n_out):
                error = output[t, o] - target[t, o]
                out[groups[e]] += error * error
        counts[groups[e]] += length * n_out
    for g in range(out.shape[0]):
        out[g] = math.sqrt(out[g] / counts[g])


@njit(**JIT)
def train(
    state: State,
    inputs: Array,
    targets: Array,
    lengths: Array,
    order: Array,
    clock: int,
    lr: float,
    momentum: float,
    slope: float,
    memory: float,
    bias: bool,
    decay: Array,
    reach: Array,
    probes: Probes,
    curves: Array,
) -> None:
    """Run ``order.shape[1]`` steps of every network, from step ``clock``: network n presents
    pattern p = ``order[n, j]``, the word ``inputs[p]`` with the target sequence
    ``targets[n, p, :lengths[n, p]]``; the biases learn only if ``bias``; probes as in
    ``net.kernel.train``."""
    iw, iv, stamp, hb, hbv, sw, sv, ow, ov, ob, obv = state
    every = probes[5]
    n_nets, n_hidden, n_out = iw.shape[0], iw.shape[2], ow.shape[2]
    steps = targets.shape[2]
    units = np.empty((steps, n_out))
    hidden = np.empty((steps, n_hidden))
    output = np.empty((steps, n_out))
    delta_out = np.empty(n_out)
    delta = np.empty(n_hidden)  # of the hidden net input at step t
    grad_row = np.empty(n_hidden)
    grad_state = np.empty((n_out, n_hidden))
    grad_output = np.empty((n_hidden, n_out))
    grad_output_bias = np.empty(n_out)
    for n in range(n_nets):
        countdown = every - clock % every
        for j in range(order.shape[1]):
            step = clock + j
            pattern = order[n, j]
            word = inputs[pattern]
            length = lengths[n, pattern]
            target = targets[n, pattern]
            lag = step - stamp[n, word]
            if lag > 0:
                _coast(iw[n, word], iv[n, word], lr * reach[lag], decay[lag])
            _forward(n, state, iw[n, word], slope, memory, length, target, units, hidden, output)
            grad_row[:] = 0.0
            grad_state[:] = 0.0
            grad_output[:] = 0.0
            grad_output_bias[:] = 0.0
            for t in range(length - 1, -1, -1):
                for o in range(n_out):
                    y = output[t, o]
                    delta_out[o] = (y - target[t, o]) * slope * y * (1.0 - y)
                    grad_output_bias[o] += delta_out[o]
                for a in range(n_hidden):
                    back = 0.0
                    for o in range(n_out):
                        grad_output[a, o] += hidden[t, a] * delta_out[o]
                        back += ow[n, a, o] * delta_out[o]
                    delta[a] = back * slope * hidden[t, a] * (1.0 - hidden[t, a])
                    grad_row[a] += delta[a]
                if t > 0:
                    for o in range(n_out):
                        for b in range(n_hidden):
                            grad_state[o, b] += units[t, o] * delta[b]
            _momentum(ow[n], ov[n], grad_output, lr, momentum)
            _momentum(sw[n], sv[n], grad_state, lr, momentum)
            if bias:
                _momentum(ob[n], obv[n], grad_output_bias, lr, momentum)
                _momentum(hb[n], hbv[n], grad_row, lr, momentum)
            _momentum(iw[n, word], iv[n, word], grad_row, lr, momentum)
            stamp[n, word] = step + 1
            countdown -= 1
            if countdown == 0:
                countdown = every
                sample = curves[n, :, (step + 1) // every]
                _probe(n, state, step + 1, lr, slope, memory, reach, probes, sample)


@njit(**JIT)
def probe(
    state: State,
    clock: int,
    lr: float,
    slope: float,
    memory: float,
    reach: Array,
    probes: Probes,
    out: Array,
) -> None:
    """``out[n, g]``: the RMSE of probe group g for network n."""
    for n in range(out.shape[0]):
        _probe(n, state, clock, lr, slope, memory, reach, probes, out[n])


@njit(**JIT)
def outputs(
    state: State,
    clock: int,
    lr: float,
    slope: float,
    memory: float,
    reach: Array,
    words: Array,
    out: Array,
) -> None:
    """``out[n, m]``: network n's outputs (steps, O) for the word ``words[m]``, learning off,
    running on its own (its outputs fed back)."""
    n_hidden, steps, n_out = state[0].shape[2], out.shape[2], out.shape[3]
    row = np.empty(n_hidden)
    units = np.empty((steps, n_out))
    hidden = np.empty((steps, n_hidden))
    for n in range(out.shape[0]):
        for m in range(words.shape[0]):
            _current_row(state[0][n], state[1][n], state[2][n], words[m], clock, lr, reach, row)
            own = out[n, m]
            _forward(n, state, row, slope, memory, steps, own, units, hidden, own)
