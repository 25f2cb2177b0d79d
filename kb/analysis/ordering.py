"""Orderings of a dictionary graph given a set of grounded words: a topological order of the
rest (there is one exactly when the grounded words break every cycle), and the exact removal of
grounded words that no cycle needs. Compiled with numba; graphs as compressed rows."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from groundwork.jit import JIT


@dataclass(frozen=True)
class Csr:
    """A graph on nodes ``0..n-1`` as compressed rows: successors and predecessors."""

    out_start: np.ndarray
    out_nodes: np.ndarray
    in_start: np.ndarray
    in_nodes: np.ndarray

    @classmethod
    def of(cls, size: int, edges: np.ndarray) -> Csr:
        """``edges`` an (m, 2) integer array of (definer, defined) pairs."""
        edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        return cls(*_rows(size, edges[:, 0], edges[:, 1]), *_rows(size, edges[:, 1], edges[:, 0]))

    @property
    def size(self) -> int:
        return len(self.out_start) - 1


def _rows(size: int, tails: np.ndarray, heads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    order = np.lexsort((heads, tails))
    start = np.zeros(size + 1, dtype=np.int64)
    np.cumsum(np.bincount(tails, minlength=size), out=start[1:])
    return start, heads[order].astype(np.int64)


def topological_order(graph: Csr, grounded: np.ndarray) -> np.ndarray | None:
    """The words outside the ``grounded`` mask in a topological order, or None if a cycle
    remains among them."""
    order = _topological_order(graph.out_start, graph.out_nodes, graph.in_start, graph.in_nodes,
                               grounded)  # fmt: skip
    return None if len(order) < graph.size - int(grounded.sum()) else order


@njit(**JIT)
def _topological_order(
    out_start: np.ndarray,
    out_nodes: np.ndarray,
    in_start: np.ndarray,
    in_nodes: np.ndarray,
    grounded: np.ndarray,
) -> np.ndarray:
    n = len(out_start) - 1
    pending = np.zeros(n, dtype=np.int64)
    for v in range(n):
        if not grounded[v]:
            for i in range(in_start[v], in_start[v + 1]):
                if not grounded[in_nodes[i]]:
                    pending[v] += 1
    stack = np.empty(n, dtype=np.int64)
    top = 0
    for v in range(n - 1, -1, -1):
        if not grounded[v] and pending[v] == 0:
            stack[top] = v
            top += 1
    order = np.empty(n, dtype=np.int64)
    count = 0
    while top > 0:
        top -= 1
        u = stack[top]
        order[count] = u
        count += 1
        for i in range(out_start[u], out_start[u + 1]):
            w = out_nodes[i]
            if not grounded[w]:
                pending[w] -= 1
                if pending[w] == 0:
                    stack[top] = w
                    top += 1
    return order[:count]


def drop_redundant(graph: Csr, grounded: np.ndarray, tried: np.ndarray) -> np.ndarray:
    """The ``grounded`` mask without the words no cycle needs, tried in the order of ``tried``.

    A word is given back its definition when it lies on no cycle of the graph without the
    other grounded words: no path leads from a word it defines back to one of its definers. The
    result is minimal (no word of it can go). ``grounded`` must break every cycle.
    """
    order = topological_order(graph, grounded)
    if order is None:
        raise ValueError("the grounded words leave a cycle")
    kept = grounded.copy()
    _drop_redundant(graph.out_start, graph.out_nodes, graph.in_start, graph.in_nodes, kept,
                    order, np.asarray(tried, dtype=np.int64))  # fmt: skip
    return kept


@njit(**JIT)
def _drop_redundant(
    out_start: np.ndarray,
    out_nodes: np.ndarray,
    in_start: np.ndarray,
    in_nodes: np.ndarray,
    grounded: np.ndarray,
    order: np.ndarray,
    tried: np.ndarray,
) -> None:
    n = len(out_start) - 1
    place = np.full(n, np.nan)
    for i in range(len(order)):
        place[order[i]] = float(i)
    seen = np.zeros(n, dtype=np.int64)  # the search that last reached a node
    is_definer = np.zeros(n, dtype=np.int64)
    stack = np.empty(n, dtype=np.int64)
    for search in range(1, len(tried) + 1):
        v = tried[search - 1]
        if not grounded[v]:
            continue
        looped = False
        latest = -np.inf
        for i in range(in_start[v], in_start[v + 1]):
            u = in_nodes[i]
            if u == v:
                looped = True
            elif not grounded[u]:
                is_definer[u] = search
                latest = max(latest, place[u])
        if looped:
            continue
        # Depth-first from the words v defines, through words no later than its last definer
        # (in a topological order a path only moves forward).
        top = 0
        earliest = np.inf
        for i in range(out_start[v], out_start[v + 1]):
            w = out_nodes[i]
            if not grounded[w]:
                earliest = min(earliest, place[w])
                if place[w] <= latest and seen[w] != search:
                    seen[w] = search
                    stack[top] = w
                    top += 1
        cycle = False
        while top > 0 and not cycle:
            top -= 1
            u = stack[top]
            if is_definer[u] == search:
                cycle = True
                break
            for i in range(out_start[u], out_start[u + 1]):
                w = out_nodes[i]
                if not grounded[w] and seen[w] != search and place[w] <= latest:
                    seen[w] = search
                    stack[top] = w
                    top += 1
        if cycle:
            continue
        grounded[v] = False
        middle = 0.5 * (latest + earliest)
        if latest < middle < earliest:
            place[v] = middle
        else:  # no room between them: a fresh order with v in it
            fresh = _topological_order(out_start, out_nodes, in_start, in_nodes, grounded)
            for i in range(len(fresh)):
                place[fresh[i]] = float(i)
