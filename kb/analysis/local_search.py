"""Simulated annealing over topological orderings (Galinier, Lemamou & Bouzidi, "Applying local
search to the feedback vertex set problem", J. Heuristics 19, 2013), compiled with numba.

The state is a sequence of the words not grounded, in an order where every definer comes before
the words it defines (so they leave no cycle). A move takes a grounded word ``v`` and puts it into
the sequence either just before the first word it defines (then its definers that come later
conflict) or just after its last definer (then the words it defines that come earlier conflict);
the conflicting words leave the sequence and are grounded instead. A move's cost is the number of
conflicts minus one: moves of cost 0 are one-for-one swaps, of cost 1 two-for-one swaps the other
way. Moves that lower the cost are always taken, others with probability ``exp(-cost / T)``.
Positions are kept as labels (floats, spaced apart and split in the middle), so a move costs
O(degree of v).

The moves run in **stages** at falling temperatures (Galinier's schedule: ``T0 = 0.6``, times
``0.99`` a stage). Between stages the **exact redundancy removal** (``kb.analysis.ordering``)
gives back every grounded word that lies on no cycle of the rest, and the next stage starts from
a fresh topological order of the words left: the two extreme positions a move tries miss words
that fit only after a reordering (on WordNet this removal takes 40 to 170 words out of a stage's
set at the start, so doing it between stages, not only at the end, gives a smaller set).

The budget is a number of moves and stages, never a time, and the random numbers come from a
seed, so the same graph, seed and budget give the same set on every machine.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from groundwork.jit import JIT
from kb.analysis.ordering import Csr, drop_redundant, topological_order

INITIAL_TEMPERATURE = 0.6
COOLING = 0.99
"""The temperature of each stage is the last one's times this."""
SPACING = 2.0**20
"""Gap between the position labels of neighbouring words after a relabelling."""


def anneal(
    graph: Csr,
    grounded: np.ndarray,
    *,
    moves: int,
    seed: int,
    stages: int,
    temperature: float = INITIAL_TEMPERATURE,
) -> np.ndarray:
    """The smallest grounding set of ``graph`` met in ``moves`` moves of simulated annealing
    spread over ``stages`` stages, starting from ``grounded`` (which must break every cycle); a
    boolean mask, minimal (no word of it lies on no cycle of the rest), never larger than
    ``grounded`` made minimal."""
    if topological_order(graph, grounded) is None:
        raise ValueError("the starting set leaves a cycle")
    tails = np.repeat(np.arange(graph.size), np.diff(graph.out_start))
    looped = np.zeros(graph.size, dtype=bool)  # a word that defines itself stays grounded
    looped[tails[tails == graph.out_nodes]] = True
    random = np.random.default_rng(seed)
    best = drop_redundant(graph, grounded, random.permutation(np.flatnonzero(grounded)))
    state = best
    stages = max(min(stages, moves), 1)
    for stage in range(stages):
        order = topological_order(graph, state)
        assert order is not None  # every stage ends with a grounding set
        state = _anneal(graph.out_start, graph.out_nodes, graph.in_start, graph.in_nodes,
                        order, looped, np.int64(moves // stages + (stage < moves % stages)),
                        np.int64(random.integers(2**31)),
                        float(temperature * COOLING**stage))  # fmt: skip
        state = drop_redundant(graph, state, random.permutation(np.flatnonzero(state)))
        if state.sum() < best.sum():
            best = state
    return best


@njit(**JIT)
def _relabel(label: np.ndarray, following: np.ndarray, head: int) -> None:
    at = head
    value = 0.0
    while at >= 0:
        label[at] = value
        value += SPACING
        at = following[at]


@njit(**JIT)
def _anneal(
    out_start: np.ndarray,
    out_nodes: np.ndarray,
    in_start: np.ndarray,
    in_nodes: np.ndarray,
    order: np.ndarray,
    looped: np.ndarray,
    moves: int,
    seed: int,
    temperature: float,
) -> np.ndarray:
    """``moves`` moves at ``temperature`` from ``order``; the grounded words at the end (the
    ``looped`` ones never move)."""
    np.random.seed(seed)
    n = len(out_start) - 1
    head, tail = n, n + 1  # sentinels around the sequence
    label = np.zeros(n + 2)
    following = np.full(n + 2, -1, dtype=np.int64)
    previous = np.full(n + 2, -1, dtype=np.int64)
    placed = np.zeros(n, dtype=np.bool_)
    at = head
    for v in order:
        following[at] = v
        previous[v] = at
        placed[v] = True
        at = v
    following[at] = tail
    previous[tail] = at
    _relabel(label, following, head)
    # The grounded words, in a list with each one's index, for drawing one at random.
    outside = np.empty(n, dtype=np.int64)
    where = np.full(n, -1, dtype=np.int64)
    count = 0
    for v in range(n):
        if not placed[v] and not looped[v]:
            outside[count] = v
            where[v] = count
            count += 1
    conflicts = np.empty(n, dtype=np.int64)
    for _ in range(moves):
        if count == 0:
            break
        v = outside[np.random.randint(count)]
        # Just before the first word v defines: its definers placed at or after it conflict.
        first = tail
        for i in range(out_start[v], out_start[v + 1]):
            w = out_nodes[i]
            if placed[w] and label[w] < label[first]:
                first = w
        before_cost = 0
        for i in range(in_start[v], in_start[v + 1]):
            u = in_nodes[i]
            if placed[u] and label[u] >= label[first]:
                before_cost += 1
        # Just after its last definer: the words it defines placed at or before it conflict.
        last = head
        for i in range(in_start[v], in_start[v + 1]):
            u = in_nodes[i]
            if placed[u] and label[u] > label[last]:
                last = u
        after_cost = 0
        for i in range(out_start[v], out_start[v + 1]):
            w = out_nodes[i]
            if placed[w] and label[w] <= label[last]:
                after_cost += 1
        before = before_cost < after_cost or (
            before_cost == after_cost and np.random.random() < 0.5
        )
        cost = (before_cost if before else after_cost) - 1
        if cost > 0 and np.random.random() >= np.exp(-cost / temperature):
            continue
        # Put v in place, then take out the words it conflicts with.
        if before:
            right = first
            left = previous[first]
        else:
            left = last
            right = following[last]
        middle = 0.5 * (label[left] + label[right])
        if not label[left] < middle < label[right]:
            _relabel(label, following, head)
            middle = 0.5 * (label[left] + label[right])
        label[v] = middle
        following[left] = v
        previous[v] = left
        following[v] = right
        previous[right] = v
        placed[v] = True
        gone = outside[count - 1]
        outside[where[v]] = gone
        where[gone] = where[v]
        where[v] = -1
        count -= 1
        taken = 0
        if before:
            for i in range(in_start[v], in_start[v + 1]):
                u = in_nodes[i]
                if placed[u] and label[u] > label[v]:
                    conflicts[taken] = u
                    taken += 1
        else:
            for i in range(out_start[v], out_start[v + 1]):
                w = out_nodes[i]
                if placed[w] and label[w] < label[v]:
                    conflicts[taken] = w
                    taken += 1
        for k in range(taken):
            u = conflicts[k]
            placed[u] = False
            following[previous[u]] = following[u]
            previous[following[u]] = previous[u]
            outside[count] = u
            where[u] = count
            count += 1
    return ~placed
