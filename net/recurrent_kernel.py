"""The recurrent network's update rule, compiled with numba: backpropagation through time with
momentum, one sequence a step, many networks at once, side by side in SIMD lanes.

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

The networks are laid out as in ``net.kernel``: blocks of L lanes (``WIDTHS``, the width a
constant of the compiled steps), the network innermost. Arrays, for B blocks, V input
words, H hidden units and O outputs (primitives + END), each with a velocity of the same shape
(stored transposed from torch, so a presented word's input weights are contiguous; the input
rows keep the same lazy momentum): ``input_weight`` (B, V, H, L), its ``stamp`` (B, V, L),
``hidden_bias`` (B, H, L), ``state_weight`` (B, O, H, L) (row o: from state unit o),
``output_weight`` (B, H, O, L), ``output_bias`` (B, O, L); targets (B, patterns, steps, O, L)
and their lengths (B, patterns, L).

The lanes of a block present patterns of different lengths: a block runs the longest, and a
lane's steps past its own length are computed and not counted (their output deltas are 0, so
every gradient they add to is unchanged, exactly: a sum that starts at +0 is never -0, and
adding ±0 to it changes nothing). Each lane does the same IEEE operations in the same order as
the network alone, so seed k of a batch equals seed k alone, bit for bit. The exponential is
the 2011 kernel's, in plain arithmetic (``net.kernel._exp``), not libm's ``exp``: glibc picks
one of several versions of ``exp`` for the CPU (with fused multiply-add or without), which
differ in the last bit now and then, so with libm's the weights depended on the CPU.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numba import literally, njit

from groundwork.jit import JIT, NOALIAS
from net import kernel

Array = np.ndarray
State = tuple[np.ndarray, ...]
"""The eleven arrays of a batch: input weight, velocity, stamp, hidden bias, velocity, state
weight, velocity, output weight, velocity, output bias, velocity."""
Probes = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, int]
"""Words, targets (B, patterns, steps, O, L), lengths (B, patterns, L), group of each pattern,
number of groups, steps between probes."""
Scratch = tuple[np.ndarray, ...]
"""The working arrays of a step (``_scratch``)."""

WIDTHS = (1, 4)
"""The networks a block may hold: fewer than the 2011 network's 16, since a lane's weights and
velocities are larger (4.6 kB a lane for the paper's lexicon: 18 kB a block of 4, in the
core's first-level cache; 74 kB a block of 16, not). Measured over 64 seeds, CPU time under
load: 1.81, 1.27, 1.08, 1.51 and 1.41 µs a seed-iteration at widths 1, 2, 4, 8 and 16."""


def lanes(n_networks: int) -> int:
    """The width of the blocks of a batch of ``n_networks`` (``kernel.lanes``)."""
    return kernel.lanes(n_networks, WIDTHS)


@njit(**JIT, inline="always")
def _sigmoid(x: float, slope: float) -> float:
    return 1.0 / (1.0 + kernel._exp(-slope * x))


@njit(**JIT, inline="always")
def _current_rows(
    weight: Array, velocity: Array, stamp: Array, word: int, clock: int, lr: float, reach: Array,
    row: Array, lanes: int,
) -> None:  # fmt: skip
    """Row ``word`` of a block's input weights as it is at step ``clock``, into ``row`` (H, L);
    the state is left alone, so reading the network never changes how it trains."""
    for lane in range(lanes):
        step = lr * reach[clock - stamp[word, lane]]
        for a in range(row.shape[0]):
            row[a, lane] = weight[word, a, lane] - step * velocity[word, a, lane]


@njit(**JIT, inline="always")
def _forward(
    row: Array,
    hidden_bias: Array,
    state_weight: Array,
    output_weight: Array,
    output_bias: Array,
    slope: float,
    memory: float,
    steps: int,
    fed: Array,
    units: Array,
    hidden: Array,
    output: Array,
    lanes: int,
) -> None:
    """State units (steps, O, L), hidden (steps, H, L) and output (steps, O, L) activations of a
    block for words whose input weights are ``row`` (H, L); ``fed`` (steps, O, L) is what the
    state units take in (``output`` itself to run on its own)."""
    n_hidden, n_out = output_weight.shape[0], output_weight.shape[1]
    for t in range(steps):
        for o in range(n_out):
            for lane in range(lanes):
                if t > 0:
                    units[t, o, lane] = memory * units[t - 1, o, lane] + fed[t - 1, o, lane]
                else:
                    units[t, o, lane] = 0.0
        for j in range(n_hidden):
            for lane in range(lanes):
                hidden[t, j, lane] = row[j, lane] + hidden_bias[j, lane]
            if t > 0:
                for o in range(n_out):
                    for lane in range(lanes):
                        hidden[t, j, lane] += state_weight[o, j, lane] * units[t, o, lane]
            for lane in range(lanes):
                hidden[t, j, lane] = _sigmoid(hidden[t, j, lane], slope)
        for o in range(n_out):
            for lane in range(lanes):
                output[t, o, lane] = output_bias[o, lane]
            for j in range(n_hidden):
                for lane in range(lanes):
                    output[t, o, lane] += output_weight[j, o, lane] * hidden[t, j, lane]
            for lane in range(lanes):
                output[t, o, lane] = _sigmoid(output[t, o, lane], slope)


@njit(**JIT, inline="always")
def _momentum(weight: Array, velocity: Array, grad: Array, lr: float, momentum: float) -> None:
    """v <- m v + g, w <- w - lr v, element by element (any shape, flattened)."""
    w, v, g = weight.ravel(), velocity.ravel(), grad.ravel()
    for a in range(w.shape[0]):
        step = momentum * v[a] + g[a]
        v[a] = step
        w[a] -= lr * step


@njit(**JIT, inline="always")
def _probe(
    block: int,
    state: State,
    clock: int,
    rates: tuple,
    reach: Array,
    probes: Probes,
    scratch: Scratch,
    out: Array,
    lanes: int,
) -> None:
    """RMSE of each group of probe patterns for the networks of ``block`` at step ``clock``, into
    ``out`` (groups, L): over every step of every target and every output unit, fed as in
    training."""
    iw, iv, stamp, hb, _, sw, _, ow, _, ob, _ = state
    lr, slope, memory = rates[1], rates[3], rates[4]
    words, targets, lengths, groups, _, _ = probes
    row, units, hidden, output = scratch[0], scratch[2], scratch[3], scratch[4]
    counts, length = scratch[14], scratch[15]
    n_out = ow.shape[2]
    out[:] = 0.0
    counts[:] = 0.0
    for e in range(words.shape[0]):
        longest = 0
        for lane in range(lanes):
            length[lane] = lengths[block, e, lane]
            longest = max(longest, length[lane])
        _current_rows(iw[block], iv[block], stamp[block], words[e], clock, lr, reach, row, lanes)
        target = targets[block, e]
        _forward(
            row, hb[block], sw[block], ow[block], ob[block], slope, memory, longest, target,
            units, hidden, output, lanes,
        )  # fmt: skip
        g = groups[e]
        for t in range(longest):
            for o in range(n_out):
                for lane in range(lanes):
                    error = output[t, o, lane] - target[t, o, lane]
                    out[g, lane] += error * error if t < length[lane] else 0.0
        for lane in range(lanes):
            counts[g, lane] += length[lane] * n_out
    for g in range(out.shape[0]):
        for lane in range(lanes):
            out[g, lane] = math.sqrt(out[g, lane] / counts[g, lane])


@njit(**JIT)
def _scratch(n_hidden: int, n_out: int, steps: int, n_groups: int, lanes: int) -> Scratch:
    """The working arrays of a block's step, each its own allocation (see ``_steps``)."""
    return (
        np.empty((n_hidden, lanes)),  # 0 row: the presented words' input weights
        np.empty((n_hidden, lanes)),  # 1 their velocity
        np.empty((steps, n_out, lanes)),  # 2 state units
        np.empty((steps, n_hidden, lanes)),  # 3 hidden activations
        np.empty((steps, n_out, lanes)),  # 4 output activations
        np.empty((steps, n_out, lanes)),  # 5 each lane's target sequence
        np.empty((n_out, lanes)),  # 6 output deltas of a step
        np.empty((n_hidden, lanes)),  # 7 hidden deltas of a step
        np.empty((n_hidden, lanes)),  # 8 gradient: the row (and the hidden bias)
        np.empty((n_out, n_hidden, lanes)),  # 9 gradient: state weights
        np.empty((n_hidden, n_out, lanes)),  # 10 gradient: output weights
        np.empty((n_out, lanes)),  # 11 gradient: output bias
        np.empty((n_groups, lanes)),  # 12 a probe's RMSE by group
        np.empty(lanes),  # 13 the error sent back to a hidden unit
        np.empty((n_groups, lanes)),  # 14 a probe's counts by group
        np.empty(lanes, dtype=np.int64),  # 15 each lane's target length
        np.empty(lanes, dtype=np.int64),  # 16 each lane's pattern
        np.empty(lanes, dtype=np.int64),  # 17 and its word
        np.empty(lanes),  # 18 the row's coasting step, lr (m + ... + m^k)
        np.empty(lanes),  # 19 and its velocity's fading, m^k
    )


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
    """Run ``order.shape[1]`` steps of every network, from step ``clock``: network n = L b + l
    (block b, lane l) presents pattern p = ``order[n, j]``, the word ``inputs[p]`` with the
    target sequence ``targets[b, p, :lengths[b, p, l], :, l]``; the biases learn only if
    ``bias``; probes as in ``net.kernel.train``."""
    rates = (clock, lr, momentum, slope, memory, bias)
    arrays = (state, inputs, targets, lengths, order, rates, decay, reach, probes, curves)
    _TRAIN[state[0].shape[3]](arrays)


def compiled_train(n_networks: int) -> Callable[[tuple], None]:
    """The compiled ``train`` a batch of ``n_networks`` calls (its width's)."""
    return _TRAIN[lanes(n_networks)]


def _train(width: int) -> Callable[[tuple], None]:
    """``train`` compiled for blocks of ``width`` networks (a constant of the compiled code)."""

    @njit(**JIT)
    def run(arrays: tuple) -> None:
        ow, targets, probes = arrays[0][7], arrays[2], arrays[8]
        scratch = _scratch(ow.shape[1], ow.shape[2], targets.shape[2], probes[4], width)
        _steps((*arrays, scratch), width)

    return run


@njit(**JIT, **NOALIAS)
def _steps(arrays: tuple, lanes: int) -> None:
    """``train``'s steps for blocks of ``lanes`` networks, ``lanes`` a constant (as
    ``net.kernel._steps``)."""
    literally(lanes)
    state, inputs, targets, lengths, order, rates, decay, reach, probes, curves, scratch = arrays
    iw, iv, stamp, hb, hbv, sw, sv, ow, ov, ob, obv = state
    clock, lr, momentum, slope, memory, bias = rates
    every = probes[5]
    row, velocity, units, hidden, output, fed, delta_out, delta = scratch[:8]
    grad_row, grad_state, grad_output, grad_output_bias, sample, back = scratch[8:14]
    length, pattern, word, coast, fade = scratch[15:]
    n_nets, n_hidden, n_out = order.shape[0], iw.shape[2], ow.shape[2]
    row_size = n_hidden * lanes
    for block in range(iw.shape[0]):
        w1, v1, st = iw[block].ravel(), iv[block].ravel(), stamp[block].ravel()
        goal = targets[block]
        countdown = every - clock % every  # steps to the next probe
        for j in range(order.shape[1]):
            step = clock + j
            longest = 0
            for lane in range(lanes):
                n = block * lanes + lane
                pattern[lane] = order[n, j] if n < n_nets else 0
                word[lane] = inputs[pattern[lane]]
                length[lane] = lengths[block, pattern[lane], lane]
                longest = max(longest, length[lane])
                lag = step - st[word[lane] * lanes + lane]
                coast[lane] = lr * reach[lag]  # no lag: w - 0 v and v 1, exactly w and v
                fade[lane] = decay[lag]
            for lane in range(lanes):  # gathered: each lane its own word's row and target
                at = word[lane] * row_size + lane
                for a in range(n_hidden):
                    v = v1[at + a * lanes]
                    row[a, lane] = w1[at + a * lanes] - coast[lane] * v
                    velocity[a, lane] = v * fade[lane]
                for t in range(longest):
                    for o in range(n_out):
                        fed[t, o, lane] = goal[pattern[lane], t, o, lane]
            _forward(
                row, hb[block], sw[block], ow[block], ob[block], slope, memory, longest, fed,
                units, hidden, output, lanes,
            )  # fmt: skip
            grad_row[:] = 0.0
            grad_state[:] = 0.0
            grad_output[:] = 0.0
            grad_output_bias[:] = 0.0
            w2 = ow[block]
            for t in range(longest - 1, -1, -1):
                # Deltas of 1/2 sum (y - t)^2 through sigmoids of slope lambda, 0 past a lane's
                # length.
                for o in range(n_out):
                    for lane in range(lanes):
                        y = output[t, o, lane]
                        d = (y - fed[t, o, lane]) * slope * y * (1.0 - y)
                        delta_out[o, lane] = d if t < length[lane] else 0.0
                        grad_output_bias[o, lane] += delta_out[o, lane]
                for a in range(n_hidden):
                    for lane in range(lanes):
                        back[lane] = 0.0
                    for o in range(n_out):
                        for lane in range(lanes):
                            d = delta_out[o, lane]
                            grad_output[a, o, lane] += hidden[t, a, lane] * d
                            back[lane] += w2[a, o, lane] * d
                    for lane in range(lanes):
                        h = hidden[t, a, lane]
                        delta[a, lane] = back[lane] * slope * h * (1.0 - h)
                        grad_row[a, lane] += delta[a, lane]
                if t > 0:
                    for o in range(n_out):
                        for b in range(n_hidden):
                            for lane in range(lanes):
                                grad_state[o, b, lane] += units[t, o, lane] * delta[b, lane]
            _momentum(w2, ov[block], grad_output, lr, momentum)
            _momentum(sw[block], sv[block], grad_state, lr, momentum)
            if bias:
                _momentum(ob[block], obv[block], grad_output_bias, lr, momentum)
                _momentum(hb[block], hbv[block], grad_row, lr, momentum)
            for lane in range(lanes):  # scattered back
                at = word[lane] * row_size + lane
                for a in range(n_hidden):
                    v = momentum * velocity[a, lane] + grad_row[a, lane]
                    v1[at + a * lanes] = v
                    w1[at + a * lanes] = row[a, lane] - lr * v
                st[word[lane] * lanes + lane] = step + 1
            countdown -= 1
            if countdown == 0:
                countdown = every
                _probe(block, state, step + 1, rates, reach, probes, scratch, sample, lanes)
                s = (step + 1) // every
                for lane in range(min(lanes, n_nets - block * lanes)):
                    for g in range(sample.shape[0]):
                        curves[block * lanes + lane, g, s] = sample[g, lane]


_TRAIN = {width: _train(width) for width in WIDTHS}
"""``train`` for each width, by width (each cached apart, compiled at its first use)."""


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
    """``out[b, g, l]``: the RMSE of probe group g for the network in lane l of block b."""
    ow, targets = state[7], probes[1]
    width = ow.shape[3]
    scratch = _scratch(ow.shape[1], ow.shape[2], targets.shape[2], out.shape[1], width)
    rates = (clock, lr, 0.0, slope, memory, False)
    for block in range(out.shape[0]):
        _probe(block, state, clock, rates, reach, probes, scratch, out[block], width)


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
    """``out[b, m, :, :, l]``: the outputs (steps, O) of the network in lane l of block b for
    the word ``words[m]``, learning off, running on its own (its outputs fed back)."""
    iw, iv, stamp, hb, _, sw, _, ow, _, ob, _ = state
    n_hidden, width = iw.shape[2], iw.shape[3]
    steps, n_out = out.shape[2], out.shape[3]
    row = np.empty((n_hidden, width))
    units = np.empty((steps, n_out, width))
    hidden = np.empty((steps, n_hidden, width))
    for block in range(out.shape[0]):
        for m in range(words.shape[0]):
            w, v, st = iw[block], iv[block], stamp[block]
            _current_rows(w, v, st, words[m], clock, lr, reach, row, width)
            own = out[block, m]
            _forward(
                row, hb[block], sw[block], ow[block], ob[block], slope, memory, steps, own,
                units, hidden, own, width,
            )  # fmt: skip
