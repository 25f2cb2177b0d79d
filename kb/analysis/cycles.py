"""Cycles of a shrunken dictionary graph: short ones to constrain the integer program, and the
test that a choice of grounded words leaves none."""

from __future__ import annotations

from collections.abc import Collection, Sequence
from collections.abc import Set as AbstractSet

from kb.analysis.reduction import ShrinkingGraph

Cycle = tuple[int, ...]


def shortest_cycle(
    graph: ShrinkingGraph,
    v: int,
    dead: AbstractSet[int] = frozenset(),
    max_length: int | None = None,
) -> Cycle | None:
    """A shortest cycle through ``v`` avoiding ``dead`` nodes (of at most ``max_length``
    nodes), or None.

    Two- and three-cycles come from set intersections; longer ones from a breadth-first search.

    >>> graph = ShrinkingGraph(4, [(0, 1), (1, 2), (2, 3), (3, 0), (1, 0)])
    >>> shortest_cycle(graph, 0), shortest_cycle(graph, 2), shortest_cycle(graph, 0, dead={1})
    ((0, 1), (2, 3, 0, 1), None)
    """
    succ, pred = graph.succ, graph.pred
    if v in dead:
        return None
    ahead = succ[v] - dead
    back = pred[v] - dead
    for w in ahead & back:
        return (v, w)
    for w in ahead:
        for x in (succ[w] & back) - dead:
            return (v, w, x)
    # Breadth-first from v, one layer (one more node on the cycle) at a time.
    parent: dict[int, int] = dict.fromkeys(ahead, v)
    parent[v] = v
    layer, distance = list(ahead), 1
    while layer and (max_length is None or distance + 2 <= max_length):
        following = []
        for u in layer:
            for w in succ[u] - dead:
                if w not in parent:
                    parent[w] = u
                    following.append(w)
                    if w in back:
                        path = [w]
                        while path[-1] != v:
                            path.append(parent[path[-1]])
                        return tuple(reversed(path))
        layer, distance = following, distance + 1
    return None


def cycles_left(graph: ShrinkingGraph, grounded: Collection[int], limit: int) -> list[Cycle]:
    """Short cycles among the words not in ``grounded``: one through each word of a cycle that no
    cycle found so far passes through, up to ``limit``; empty when ``grounded`` breaks them all."""
    dead = set(grounded)
    alive = [v for v in graph.succ if v not in dead]
    residual = ShrinkingGraph(0, ())
    residual.succ = {v: graph.succ[v] - dead for v in alive}
    residual.pred = {v: graph.pred[v] - dead for v in alive}
    labels = residual.component_labels()
    sizes: dict[int, int] = {}
    for label in labels.values():
        sizes[label] = sizes.get(label, 0) + 1
    on_cycles = [v for v in alive if sizes[labels[v]] > 1]
    covered: set[int] = set()
    found: list[Cycle] = []
    for v in on_cycles:
        if v in covered:
            continue
        cycle = shortest_cycle(residual, v)
        if cycle is None:  # pragma: no cover - every node of a strong component is on a cycle
            continue
        found.append(cycle)
        covered.update(cycle)
        if len(found) >= limit:
            break
    return found


def topological_order(graph: ShrinkingGraph, grounded: Collection[int]) -> list[int] | None:
    """The remaining nodes in a topological order, or None if a cycle remains."""
    dead = set(grounded)
    indegree = {v: len(graph.pred[v] - dead) for v in graph.succ if v not in dead}
    ready = [v for v, d in indegree.items() if d == 0]
    order: list[int] = []
    while ready:
        u = ready.pop()
        order.append(u)
        for w in graph.succ[u]:
            if w in indegree:
                indegree[w] -= 1
                if indegree[w] == 0:
                    ready.append(w)
    return order if len(order) == len(indegree) else None


def drop_redundant(graph: ShrinkingGraph, grounded: Sequence[int]) -> list[int]:
    """``grounded`` without the words that no cycle needs, tried last-chosen first.

    A word can be given back a definition if, in a topological order of the rest, all its
    definers come before all the words it defines; it then takes a place between them.
    ``grounded`` must break every cycle.
    """
    order = topological_order(graph, grounded)
    assert order is not None, "drop_redundant needs a feedback vertex set"
    place: dict[int, float] = {v: float(i) for i, v in enumerate(order)}
    kept = set(grounded)
    for v in reversed(grounded):
        if v in graph.succ[v]:
            continue
        before = max((place[u] for u in graph.pred[v] if u in place), default=None)
        after = min((place[w] for w in graph.succ[v] if w in place), default=None)
        slot = _between(before, after)
        if slot is not None:
            kept.discard(v)
            place[v] = slot
    return [v for v in grounded if v in kept]


def _between(before: float | None, after: float | None) -> float | None:
    if before is None and after is None:
        return 0.0
    if before is None:
        return after - 1.0  # type: ignore[operator]
    if after is None:
        return before + 1.0
    middle = (before + after) / 2
    return middle if before < middle < after else None
