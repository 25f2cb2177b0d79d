"""Two-for-one swaps: two grounded words given back their definitions for one word grounded
instead, each swap making the set one word smaller (the local search of the PACE 2022 heuristic
solvers, done here exactly rather than only at the two positions an annealing move tries).

For a grounded word ``v``, the words that lie on **every** cycle of the graph without the rest
of the set through ``v`` are the ones whose grounding lets ``v`` go (one-for-one swaps): in the
acyclic rest, they are the dominators of ``v``'s definers seen from the words ``v`` defines, all
cycles through ``v`` running from the latter to the former. They are computed in one pass over
the rest in topological order (the immediate dominator of a word is the nearest common
dominator of its definers). Two grounded words ``u`` and ``v`` that share such a word ``x`` can
both go for ``x`` unless a cycle runs through both of them and not ``x``, which searches from
``u`` and ``v`` check. A round finds every word's dominators, takes the two-for-one swaps in a
seeded order, each checked against the set as it is then, then the one-for-one swaps the same
way (a plateau move: the size stays, the set moves on, and the next round finds other
two-for-one swaps), and makes the set minimal (a swap can leave other words redundant). On
WordNet's largest component, 10 rounds take 2,432 annealed words to 2,402 and 40 rounds to
2,390; four times the annealing moves instead gave 2,421.

The budget is a number of rounds and the order comes from a seed, so the same graph, set, seed
and budget give the same set on every machine.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from groundwork.jit import JIT
from kb.analysis.ordering import Csr, drop_redundant, topological_order


def swap_two_for_one(graph: Csr, grounded: np.ndarray, *, rounds: int, seed: int) -> np.ndarray:
    """The smallest set met in ``rounds`` rounds of swaps from ``grounded`` (a grounding set of
    ``graph``, as a mask); minimal, never larger than ``grounded`` made minimal."""
    random = np.random.default_rng(seed)
    state = drop_redundant(graph, grounded, random.permutation(np.flatnonzero(grounded)))
    best = state.copy()
    for _ in range(rounds):
        order = topological_order(graph, state)
        assert order is not None  # every round ends with a grounding set
        swapped = _swap_round(graph.out_start, graph.out_nodes, graph.in_start, graph.in_nodes,
                              state, order, np.int64(random.integers(2**31)))  # fmt: skip
        if swapped < 0:  # no word of the set can be swapped for another
            break
        state = drop_redundant(graph, state, random.permutation(np.flatnonzero(state)))
        if state.sum() < best.sum():
            best = state.copy()
    return best


def dominators(graph: Csr, grounded: np.ndarray) -> list[np.ndarray]:
    """For each word, the words outside ``grounded`` that lie on every cycle through it in the
    graph without the other grounded words (empty for a word not grounded, or on no cycle)."""
    order = topological_order(graph, grounded)
    if order is None:
        raise ValueError("the grounded words leave a cycle")
    starts, nodes = _all_dominators(graph.out_start, graph.out_nodes, graph.in_start,
                                    graph.in_nodes, grounded, order)  # fmt: skip
    return [nodes[starts[v] : starts[v + 1]] for v in range(graph.size)]


@njit(**JIT)
def _places(n: int, order: np.ndarray) -> np.ndarray:
    place = np.full(n, n, dtype=np.int64)
    for i in range(len(order)):
        place[order[i]] = i
    return place


@njit(**JIT)
def _dominators_of(
    v: int,
    out_start: np.ndarray,
    out_nodes: np.ndarray,
    in_start: np.ndarray,
    in_nodes: np.ndarray,
    grounded: np.ndarray,
    order: np.ndarray,
    place: np.ndarray,
    stamp: np.ndarray,
    idom: np.ndarray,
    depth: np.ndarray,
    region: np.ndarray,
    found: np.ndarray,
) -> int:
    """The words outside ``grounded`` on every cycle through ``v`` into ``found``, how many;
    -1 if no cycle runs through ``v`` (it is redundant). ``stamp[w] == v + 1`` marks the words
    reached from ``v`` (``v`` itself is the root, depth 0)."""
    n = len(out_start) - 1
    mark = v + 1
    latest = -1
    for i in range(in_start[v], in_start[v + 1]):
        u = in_nodes[i]
        if u == v:
            return 0  # it defines itself: only it breaks that cycle
        if not grounded[u]:
            latest = max(latest, place[u])
    # The words reachable from v's words through words no later than its last definer (the
    # search starts from v, which is grounded and so never reached again: region[0]).
    region[0] = v
    count = 1
    head = 0
    while head < count:
        u = region[head]
        head += 1
        for i in range(out_start[u], out_start[u + 1]):
            w = out_nodes[i]
            if not grounded[w] and place[w] <= latest and stamp[w] != mark:
                stamp[w] = mark
                region[count] = w
                count += 1
    if count == 1:
        return -1
    # The words reached, in topological order: a scan of the order between the first and the
    # last of them (cheaper than sorting them: they fill most of that stretch).
    earliest = latest
    for k in range(1, count):
        earliest = min(earliest, place[region[k]])
    idom[v] = v
    depth[v] = 0
    for k in range(earliest, latest + 1):
        w = order[k]
        if stamp[w] != mark:
            continue
        best = -1
        for i in range(in_start[w], in_start[w + 1]):
            u = in_nodes[i]
            if u == v:
                p = v
            elif stamp[u] == mark and place[u] < place[w]:
                p = u
            else:
                continue
            best = p if best < 0 else _meet(best, p, idom, depth)
        idom[w] = best
        depth[w] = depth[best] + 1
    # The sink: v again, entered from its definers that were reached.
    best = -1
    for i in range(in_start[v], in_start[v + 1]):
        u = in_nodes[i]
        if not grounded[u] and stamp[u] == mark:
            best = u if best < 0 else _meet(best, u, idom, depth)
    if best < 0:
        return -1
    taken = 0
    while best != v and taken < n:
        found[taken] = best
        taken += 1
        best = idom[best]
    return taken


@njit(**JIT)
def _meet(a: int, b: int, idom: np.ndarray, depth: np.ndarray) -> int:
    while a != b:
        if depth[a] >= depth[b]:
            a = idom[a]
        else:
            b = idom[b]
    return a


@njit(**JIT)
def _all_dominators(
    out_start: np.ndarray,
    out_nodes: np.ndarray,
    in_start: np.ndarray,
    in_nodes: np.ndarray,
    grounded: np.ndarray,
    order: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    n = len(out_start) - 1
    place = _places(n, order)
    stamp = np.zeros(n, dtype=np.int64)
    idom = np.zeros(n, dtype=np.int64)
    depth = np.zeros(n, dtype=np.int64)
    region = np.empty(n, dtype=np.int64)
    found = np.empty(n, dtype=np.int64)
    starts = np.zeros(n + 1, dtype=np.int64)
    nodes = []
    for v in range(n):
        if grounded[v]:
            taken = _dominators_of(v, out_start, out_nodes, in_start, in_nodes, grounded,
                                   order, place, stamp, idom, depth, region, found)  # fmt: skip
            for k in range(max(taken, 0)):
                nodes.append(found[k])
        starts[v + 1] = len(nodes)
    return starts, np.array(nodes, dtype=np.int64)


@njit(**JIT)
def _swap_pairs(
    out_start: np.ndarray,
    out_nodes: np.ndarray,
    in_start: np.ndarray,
    in_nodes: np.ndarray,
    grounded: np.ndarray,
    order: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (x, v): grounding x lets the grounded v go (``_all_dominators``, listed flat)."""
    starts, x_of = _all_dominators(out_start, out_nodes, in_start, in_nodes, grounded, order)
    v_of = np.empty(len(x_of), dtype=np.int64)
    for v in range(len(starts) - 1):
        v_of[starts[v] : starts[v + 1]] = v
    return x_of, v_of


@njit(**JIT)
def _swap_round(
    out_start: np.ndarray,
    out_nodes: np.ndarray,
    in_start: np.ndarray,
    in_nodes: np.ndarray,
    grounded: np.ndarray,
    order: np.ndarray,
    seed: int,
) -> int:
    """One round of swaps on ``grounded`` (changed in place): two-for-one swaps, then
    one-for-one swaps; how many two-for-one swaps were made, -1 if no swap was possible."""
    np.random.seed(seed)
    n = len(out_start) - 1
    x_of, v_of = _swap_pairs(out_start, out_nodes, in_start, in_nodes, grounded, order)
    if len(x_of) == 0:
        return -1
    shuffle = np.random.permutation(n)
    by = np.argsort(shuffle[x_of] * n + shuffle[v_of], kind="mergesort")
    x_of, v_of = x_of[by], v_of[by]
    seen = np.zeros(n, dtype=np.int64)
    stack = np.empty(n, dtype=np.int64)
    search = 0
    swapped = 0
    start = 0
    while start < len(x_of):
        end = start
        while end < len(x_of) and x_of[end] == x_of[start]:
            end += 1
        x = x_of[start]
        done = False
        for a in range(start, end):
            if done:
                break
            u = v_of[a]
            if grounded[x] or not grounded[u]:
                continue
            for b in range(a + 1, end):
                w = v_of[b]
                if not grounded[w]:
                    continue
                # Both u and w go, x is grounded: a cycle left runs through u or w.
                grounded[x] = True
                grounded[u] = False
                grounded[w] = False
                search += 1
                if _acyclic_through(u, w, out_start, out_nodes, grounded, seen, search, stack):
                    swapped += 1
                    done = True
                    break
                grounded[x] = False
                grounded[u] = True
                grounded[w] = True
        start = end
    # One-for-one swaps, in a random order: the set's size stays, but which words are in it
    # moves on, and the next round finds other two-for-one swaps.
    for k in np.random.permutation(len(x_of)):
        x, v = x_of[k], v_of[k]
        if grounded[x] or not grounded[v]:
            continue
        grounded[x] = True
        grounded[v] = False
        search += 1
        if not _acyclic_through(v, v, out_start, out_nodes, grounded, seen, search, stack):
            grounded[x] = False
            grounded[v] = True
    return swapped


@njit(**JIT)
def _acyclic_through(
    u: int,
    w: int,
    out_start: np.ndarray,
    out_nodes: np.ndarray,
    grounded: np.ndarray,
    seen: np.ndarray,
    search: int,
    stack: np.ndarray,
) -> bool:
    """Whether no cycle of the words outside ``grounded`` runs through ``u`` or ``w``, knowing
    that the rest was acyclic with both grounded: a cycle through either is found by a search
    from it that comes back to it (through the other or not)."""
    for s in (u, w):
        stack[0] = s
        top = 1
        while top > 0:
            top -= 1
            y = stack[top]
            for i in range(out_start[y], out_start[y + 1]):
                z = out_nodes[i]
                if z == s:
                    return False
                if not grounded[z] and seen[z] != search * 2 + (s == w):
                    seen[z] = search * 2 + (s == w)
                    stack[top] = z
                    top += 1
    return True
