"""The update rule, compiled with numba: online backpropagation with momentum, many networks
at once, the networks side by side in SIMD lanes.

The networks of a batch (one per seed) are laid out in blocks of L lanes (one of ``WIDTHS``:
16, or fewer for a smaller batch), the network innermost: every array has a block axis first
and a lane axis last, so one step of the networks of a block is the same arithmetic on L
adjacent numbers, and a block's weights (25 kB for the paper's network) stay in the core's
first-level cache for all the steps of a call. The steps are compiled once for each width
(``_steps``), the width a constant: every loop over the lanes is then unrolled and done in
SIMD registers (numba's straight-line vectoriser, ``groundwork.jit``), and one seed alone
runs a width of 1, no padding and no loop over lanes. Forward and backward pass are one loop
over a block's steps. A lane computes exactly what it would compute alone (the same IEEE
operations in the same order, no fused multiply-add, the exponential in plain arithmetic
(``_exp``) rather than a library call), so seed k of a batch equals seed k run alone, bit for
bit, whatever the width; lanes past the last network are padding, computed and ignored.

Arrays, for B blocks, V input words, H hidden units, P output units (primitives) and L lanes:

- ``hidden_weight`` (B, V, H, L): row i holds the weights from input word i (torch's
  ``Linear.weight`` transposed, so a presented word's weights are contiguous);
  ``hidden_bias`` (B, H, L); ``output_weight`` (B, H, P, L), also transposed; ``output_bias``
  (B, P, L);
- a velocity (momentum buffer) of the same shape for each;
- ``stamp`` (B, V, L): the step up to which each row of the hidden weights is brought.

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
from collections.abc import Callable

import numpy as np
from llvmlite import ir
from numba import literally, njit, types
from numba.extending import intrinsic

from groundwork.jit import JIT, NOALIAS

Array = np.ndarray
State = tuple[np.ndarray, ...]
"""The nine arrays of a batch: hidden weight, velocity, stamp, hidden bias, velocity, output
weight, velocity, output bias, velocity."""
Probes = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]
"""Words, targets (B, patterns, P, L), group of each pattern, patterns per group, and the steps
between two probes."""
Scratch = tuple[np.ndarray, ...]
"""The working arrays of a step (``_scratch``)."""

WIDTHS = (1, 4, 16)
"""The networks a block may hold, each compiled apart (``lanes``): 16 fill the SIMD registers
several times over and keep a block's arrays in the core's cache; a batch of fewer networks
takes the least width that holds it, so one seed alone computes no padding."""


def lanes(n_networks: int, widths: tuple[int, ...] = WIDTHS) -> int:
    """The width of the blocks of a batch of ``n_networks``, one of ``widths``.

    >>> [lanes(n) for n in (1, 2, 4, 5, 16, 1000)]
    [1, 4, 4, 16, 16, 16]
    """
    return next((width for width in widths if width >= n_networks), widths[-1])


_SCALE = 32 / math.log(2)
_LN2_HIGH = 6.93147180369123816490e-01 / 32  # ln 2 / 32 to 32 bits: k _LN2_HIGH is exact
_LN2_LOW = 1.90821492927058770002e-10 / 32  # the rest of ln 2 / 32
_TAYLOR = tuple(1.0 / math.factorial(k) for k in range(6, -1, -1))
_FRACTIONS = np.array([float.fromhex(v) for v in (
    "0x1.0000000000000p+0", "0x1.059b0d3158574p+0", "0x1.0b5586cf9890fp+0", "0x1.11301d0125b51p+0",
    "0x1.172b83c7d517bp+0", "0x1.1d4873168b9aap+0", "0x1.2387a6e756238p+0", "0x1.29e9df51fdee1p+0",
    "0x1.306fe0a31b715p+0", "0x1.371a7373aa9cbp+0", "0x1.3dea64c123422p+0", "0x1.44e086061892dp+0",
    "0x1.4bfdad5362a27p+0", "0x1.5342b569d4f82p+0", "0x1.5ab07dd485429p+0", "0x1.6247eb03a5585p+0",
    "0x1.6a09e667f3bcdp+0", "0x1.71f75e8ec5f74p+0", "0x1.7a11473eb0187p+0", "0x1.82589994cce12p+0",
    "0x1.8ace5422aa0dbp+0", "0x1.93737b0cdc5e5p+0", "0x1.9c49182a3f090p+0", "0x1.a5503b23e255cp+0",
    "0x1.ae89f995ad3adp+0", "0x1.b7f76f2fb5e47p+0", "0x1.c199bdd85529cp+0", "0x1.cb720dcef9069p+0",
    "0x1.d5818dcfba487p+0", "0x1.dfc97337b9b5fp+0", "0x1.ea4afa2a490dap+0", "0x1.f50765b6e4540p+0",
)])  # fmt: skip
"""2^(j/32) for j = 0 ... 31, written out: the values ``numpy.exp2`` gave with its AVX-512 code,
which every figure was trained with (entries 19 and 23 one ulp below the correctly rounded
values). Computed at import, the table depended on the CPU: without AVX-512, numpy's exp2 is
libm's, correctly rounded there, and the kernels (which hold the table as a constant) trained
other weights."""


@intrinsic
def _power_of_two(typingctx: object, m: types.Integer) -> tuple:
    """2^m for an integer -1022 <= m <= 1023, made from its bits (no table, so it vectorises)."""

    def codegen(context: object, builder: ir.IRBuilder, signature: object, args: list) -> ir.Value:
        i64 = ir.IntType(64)
        biased = builder.add(builder.sext(args[0], i64), ir.Constant(i64, 1023))
        return builder.bitcast(builder.shl(biased, ir.Constant(i64, 52)), ir.DoubleType())

    return types.float64(m), codegen


@njit(**JIT, inline="always")
def _exp(x: float) -> float:
    """e^x to within 2 ulp in the normal range, in plain arithmetic (so it vectorises, and a
    lane computes what a scalar does): x = (32 m + j) ln 2 / 32 + r with |r| <= ln 2 / 64,
    e^r by its Taylor series to r^6 (remainder < 4e-18), times 2^(j/32) from a table, times
    2^m as 2^(m/2) 2^(m - m/2) (each a normal number, made from its bits: the product rounds
    once, as a product by 2^m does)."""
    x = min(max(x, -746.0), 710.0)
    k = math.floor(x * _SCALE + 0.5)
    r = (x - k * _LN2_HIGH) - k * _LN2_LOW
    p = _TAYLOR[0]
    for c in _TAYLOR[1:]:
        p = p * r + c
    m = k >> 5
    half = m >> 1
    return p * _FRACTIONS[k & 31] * _power_of_two(half) * _power_of_two(m - half)


@njit(**JIT, inline="always")
def _sigmoid(x: float, slope: float) -> float:
    return 1.0 / (1.0 + _exp(-slope * x))


@njit(**JIT, inline="always")
def _forward(
    row: Array,
    hidden_bias: Array,
    output_weight: Array,
    output_bias: Array,
    slope: float,
    hidden: Array,
    output: Array,
    lanes: int,
) -> None:
    """Hidden (H, L) and output (P, L) activations of a block for localist inputs whose hidden
    weights are ``row`` (H, L)."""
    n_hidden, n_out = output_weight.shape[0], output_weight.shape[1]
    for a in range(n_hidden):
        for lane in range(lanes):
            hidden[a, lane] = _sigmoid(row[a, lane] + hidden_bias[a, lane], slope)
    for o in range(n_out):
        for lane in range(lanes):
            output[o, lane] = output_bias[o, lane]
    for a in range(n_hidden):
        for o in range(n_out):
            for lane in range(lanes):
                output[o, lane] += output_weight[a, o, lane] * hidden[a, lane]
    for o in range(n_out):
        for lane in range(lanes):
            output[o, lane] = _sigmoid(output[o, lane], slope)


@njit(**JIT, inline="always")
def _current_rows(
    weight: Array, velocity: Array, stamp: Array, word: int, clock: int, lr: float, reach: Array,
    row: Array, lanes: int,
) -> None:  # fmt: skip
    """Row ``word`` of a block's hidden weights as it is at step ``clock``, into ``row`` (H, L);
    the state is left alone, so reading the network never changes how it trains."""
    for a in range(row.shape[0]):
        for lane in range(lanes):
            step = lr * reach[clock - stamp[word, lane]]
            row[a, lane] = weight[word, a, lane] - step * velocity[word, a, lane]


@njit(**JIT, inline="always")
def _probe(
    block: int,
    state: State,
    clock: int,
    lr: float,
    slope: float,
    reach: Array,
    probes: Probes,
    scratch: Scratch,
    out: Array,
    lanes: int,
) -> None:
    """RMSE of each group of the patterns ``probes`` for the networks of ``block`` at step
    ``clock``, into ``out`` (groups, L)."""
    hw, hv, stamp, hb, _, ow, _, ob, _ = state
    words, targets, groups, counts, _ = probes
    row, hidden, output = scratch[0], scratch[2], scratch[3]
    n_out = ow.shape[2]
    out[:] = 0.0
    for e in range(words.shape[0]):
        _current_rows(hw[block], hv[block], stamp[block], words[e], clock, lr, reach, row, lanes)
        _forward(row, hb[block], ow[block], ob[block], slope, hidden, output, lanes)
        g = groups[e]
        for o in range(n_out):
            for lane in range(lanes):
                error = output[o, lane] - targets[block, e, o, lane]
                out[g, lane] += error * error
    for g in range(out.shape[0]):
        for lane in range(lanes):
            out[g, lane] = math.sqrt(out[g, lane] / (counts[g] * n_out))


@njit(**JIT)
def _scratch(n_hidden: int, n_out: int, n_groups: int, lanes: int) -> Scratch:
    """The working arrays of a block's step, each its own allocation (see ``_steps``)."""
    return (
        np.empty((n_hidden, lanes)),  # row: the presented word's hidden weights
        np.empty((n_hidden, lanes)),  # its velocity
        np.empty((n_hidden, lanes)),  # hidden activations
        np.empty((n_out, lanes)),  # output activations
        np.empty((n_out, lanes)),  # output deltas
        np.empty((n_hidden, lanes)),  # hidden deltas
        np.empty((n_groups, lanes)),  # a probe's RMSE by group
        np.empty(lanes),  # the row's coasting step: lr (m + ... + m^k) after k steps away
        np.empty(lanes),  # and its velocity's fading, m^k
        np.empty(lanes),  # the error sent back to a hidden unit
        np.empty(lanes, dtype=np.int64),  # each lane's pattern
        np.empty(lanes, dtype=np.int64),  # and its word
    )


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

    ``state`` is the nine arrays (weights and velocities, as in the module docstring), in
    blocks of one of the ``WIDTHS``; network n = L b + l (block b, lane l) presents pattern
    p = ``order[n, j]`` at step ``clock + j``: the word ``inputs[p]`` with the target
    ``targets[b, p, :, l]``. ``probes`` is (words, targets, groups, counts, every): when the
    steps done reach a multiple s of ``every``, the RMSE of each group of probe patterns goes
    into ``curves[n, :, s // every]``.
    """
    rates = (clock, lr, momentum, slope, bias)
    arrays = (state, inputs, targets, order, rates, decay, reach, probes, curves)
    _TRAIN[state[5].shape[3]](arrays)


def compiled_train(n_networks: int) -> Callable[[tuple], None]:
    """The compiled ``train`` a batch of ``n_networks`` calls (its width's)."""
    return _TRAIN[lanes(n_networks)]


def _train(width: int) -> Callable[[tuple], None]:
    """``train`` compiled for blocks of ``width`` networks (a constant of the compiled code),
    so a process compiles or loads only the widths it uses."""

    @njit(**JIT)
    def run(arrays: tuple) -> None:
        state, probes = arrays[0], arrays[7]
        ow = state[5]
        scratch = _scratch(ow.shape[1], ow.shape[2], probes[3].shape[0], width)
        _steps((*arrays, scratch), width)

    return run


@njit(**JIT, **NOALIAS)
def _steps(arrays: tuple, lanes: int) -> None:
    """``train``'s steps for blocks of ``lanes`` networks, ``lanes`` a constant: every loop over
    the lanes is unrolled and done in SIMD registers, and no array aliases another (the
    working arrays are separate allocations), so the compiler may keep values in registers
    across them."""
    literally(lanes)
    state, inputs, targets, order, rates, decay, reach, probes, curves, scratch = arrays
    hw, hv, stamp, hb, hbv, ow, ov, ob, obv = state
    clock, lr, momentum, slope, bias = rates
    every = probes[4]
    row, velocity, hidden, output, delta_out, delta_hidden, sample = scratch[:7]
    coast, fade, back, pattern, word = scratch[7:]
    n_nets, n_hidden, n_out = order.shape[0], hw.shape[2], ow.shape[2]
    row_size = n_hidden * lanes
    for block in range(hw.shape[0]):
        w1, v1, st = hw[block].ravel(), hv[block].ravel(), stamp[block].ravel()
        b1, u1 = hb[block], hbv[block]
        w2, v2, b2, u2 = ow[block], ov[block], ob[block], obv[block]
        goal = targets[block]
        countdown = every - clock % every  # steps to the next probe
        for j in range(order.shape[1]):
            step = clock + j
            for lane in range(lanes):
                n = block * lanes + lane
                pattern[lane] = order[n, j] if n < n_nets else 0
                word[lane] = inputs[pattern[lane]]
                lag = step - st[word[lane] * lanes + lane]
                coast[lane] = lr * reach[lag]  # no lag: w - 0 v and v 1, exactly w and v
                fade[lane] = decay[lag]
            for lane in range(lanes):  # gathered: each lane its own word's row
                at = word[lane] * row_size + lane
                for a in range(n_hidden):
                    v = v1[at + a * lanes]
                    row[a, lane] = w1[at + a * lanes] - coast[lane] * v
                    velocity[a, lane] = v * fade[lane]
            _forward(row, b1, w2, b2, slope, hidden, output, lanes)
            # Deltas of 1/2 sum (y - t)^2 through sigmoids of slope lambda: f' = lambda y (1 - y).
            for o in range(n_out):
                for lane in range(lanes):
                    y = output[o, lane]
                    target = goal[pattern[lane], o, lane]
                    delta_out[o, lane] = (y - target) * slope * y * (1.0 - y)
            # One pass over the output weights: the error sent back through each (before its
            # update, as backpropagation wants), then its update.
            for a in range(n_hidden):
                for lane in range(lanes):
                    back[lane] = 0.0
                for o in range(n_out):
                    for lane in range(lanes):
                        w = w2[a, o, lane]
                        back[lane] += w * delta_out[o, lane]
                        v = momentum * v2[a, o, lane] + hidden[a, lane] * delta_out[o, lane]
                        v2[a, o, lane] = v
                        w2[a, o, lane] = w - lr * v
                for lane in range(lanes):
                    h = hidden[a, lane]
                    delta_hidden[a, lane] = back[lane] * slope * h * (1.0 - h)
            if bias:
                for o in range(n_out):
                    for lane in range(lanes):
                        v = momentum * u2[o, lane] + delta_out[o, lane]
                        u2[o, lane] = v
                        b2[o, lane] -= lr * v
                for a in range(n_hidden):
                    for lane in range(lanes):
                        v = momentum * u1[a, lane] + delta_hidden[a, lane]
                        u1[a, lane] = v
                        b1[a, lane] -= lr * v
            for lane in range(lanes):  # scattered back
                at = word[lane] * row_size + lane
                for a in range(n_hidden):
                    v = momentum * velocity[a, lane] + delta_hidden[a, lane]
                    v1[at + a * lanes] = v
                    w1[at + a * lanes] = row[a, lane] - lr * v
                st[word[lane] * lanes + lane] = step + 1
            countdown -= 1
            if countdown == 0:
                countdown = every
                _probe(block, state, step + 1, lr, slope, reach, probes, scratch, sample, lanes)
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
    reach: Array,
    words: Array,
    targets: Array,
    groups: Array,
    counts: Array,
    out: Array,
) -> None:
    """``out[b, g, l]``: the RMSE of group g of the patterns (word, target) for the network in
    lane l of block b."""
    ow = state[5]
    lanes = ow.shape[3]
    scratch = _scratch(ow.shape[1], ow.shape[2], out.shape[1], lanes)
    probes = (words, targets, groups, counts, 0)
    for block in range(out.shape[0]):
        _probe(block, state, clock, lr, slope, reach, probes, scratch, out[block], lanes)


@njit(**JIT)
def activations(
    state: State, clock: int, lr: float, slope: float, reach: Array, words: Array, out: Array
) -> None:
    """``out[b, m, :, l]``: the output of the network in lane l of block b for the localist
    input ``words[m]``, learning off."""
    hw, hv, stamp, hb, _, ow, _, ob, _ = state
    n_hidden, lanes = hw.shape[2], hw.shape[3]
    row = np.empty((n_hidden, lanes))
    hidden = np.empty((n_hidden, lanes))
    for block in range(out.shape[0]):
        for m in range(words.shape[0]):
            _current_rows(
                hw[block], hv[block], stamp[block], words[m], clock, lr, reach, row, lanes
            )
            _forward(row, hb[block], ow[block], ob[block], slope, hidden, out[block, m], lanes)


@njit(**JIT)
def catch_up(state: State, clock: int, lr: float, decay: Array, reach: Array) -> None:
    """Bring every row of every network's hidden weights up to step ``clock``."""
    hw, hv, stamp = state[0], state[1], state[2]
    lanes = hw.shape[3]
    for block in range(hw.shape[0]):
        for word in range(hw.shape[1]):
            for lane in range(lanes):
                lag = clock - stamp[block, word, lane]
                for a in range(hw.shape[2]):
                    hw[block, word, a, lane] -= lr * reach[lag] * hv[block, word, a, lane]
                    hv[block, word, a, lane] *= decay[lag]
                stamp[block, word, lane] = clock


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
