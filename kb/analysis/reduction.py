"""The reduction rules of the feedback vertex set problem (Levy & Low, 1988), on a graph that
shrinks in place.

Each rule keeps at least one minimum feedback vertex set: a word of in-degree or out-degree 0 is
on no cycle (drop it); a word that defines itself must be grounded (take it); a word with one
definer, or that defines one word, lies on a cycle only through that neighbour, so it can be
bypassed (its edges rerouted through the neighbour, the neighbour taken instead of it). Between
strongly connected components no cycle runs, so those edges go too, which lets the rules fire
again; so do the edge rules PIE and DOME and the clique rule CORE of Lin & Jou (2000), "On
computing the minimum feedback vertex set of a directed graph by contraction operations", IEEE
Trans. CAD 19(3).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np


class ShrinkingGraph:
    """A directed graph on integer nodes as successor and predecessor sets.

    >>> graph = ShrinkingGraph(3, [(0, 1), (1, 2), (2, 0), (2, 2)])
    >>> graph.reduce()
    [2]
    >>> len(graph)
    0
    """

    def __init__(self, size: int, edges: Iterable[tuple[int, int]]) -> None:
        self.succ: dict[int, set[int]] = {v: set() for v in range(size)}
        self.pred: dict[int, set[int]] = {v: set() for v in range(size)}
        for u, v in edges:
            self.succ[u].add(v)
            self.pred[v].add(u)

    def __len__(self) -> int:
        return len(self.succ)

    def copy(self) -> ShrinkingGraph:
        clone = ShrinkingGraph(0, ())
        clone.succ = {v: set(s) for v, s in self.succ.items()}
        clone.pred = {v: set(p) for v, p in self.pred.items()}
        return clone

    def edges(self) -> int:
        return sum(map(len, self.succ.values()))

    def remove(self, v: int, touched: list[int]) -> None:
        """Delete ``v`` and its edges; its neighbours go on ``touched``."""
        for w in self.succ.pop(v):
            if w != v:
                self.pred[w].discard(v)
                touched.append(w)
        for u in self.pred.pop(v):
            if u != v:
                self.succ[u].discard(v)
                touched.append(u)

    def reduce(
        self, touched: Iterable[int] | None = None, changed: set[int] | None = None
    ) -> list[int]:
        """Apply the rules until none applies (to ``touched`` nodes and whatever they change,
        or to every node); return the nodes the self-loop rule took, in the order taken.

        ``changed`` collects every node whose edges the rules changed.
        """
        taken: list[int] = []
        queue = list(self.succ if touched is None else touched)
        while queue:
            v = queue.pop()
            if changed is not None:
                changed.add(v)
            succ = self.succ.get(v)
            if succ is None:
                continue
            pred = self.pred[v]
            if v in succ:
                taken.append(v)
                self.remove(v, queue)
            elif not succ or not pred:
                self.remove(v, queue)
            elif len(pred) == 1 or len(succ) == 1:
                self._bypass(v, queue)
        return taken

    def _bypass(self, v: int, queue: list[int]) -> None:
        """Reroute every path through ``v`` (one definer or one defined word) and delete it."""
        pred, succ = list(self.pred[v]), list(self.succ[v])
        self.remove(v, queue)
        for u in pred:
            for w in succ:
                self.succ[u].add(w)
                self.pred[w].add(u)
        queue.extend(pred)
        queue.extend(succ)

    def split_components(self) -> bool:
        """Delete the edges between strongly connected components; True if any went."""
        labels = self.component_labels()
        return self._cut(
            [(u, w) for u, s in self.succ.items() for w in s if labels[u] != labels[w]]
        )

    def remove_acyclic_edges(self) -> bool:
        """PIE (Lin & Jou, 2000): a one-way edge that lies on no cycle of one-way edges can go.

        Every cycle through it also runs through a two-way pair, and any grounding set holds a
        word of each pair; True if any edge went.
        """
        one_way = [(u, w) for u, s in self.succ.items() for w in s if u not in self.succ[w]]
        labels = _labels_of(list(self.succ), one_way)
        return self._cut([(u, w) for u, w in one_way if labels[u] != labels[w]])

    def remove_dominated_edges(self) -> bool:
        """DOME (Lin & Jou, 2000): a one-way edge u -> w can go if every one-way definer of u
        also defines w, or every one-way defined word of w is also defined by u: each cycle
        through it has a shortcut that avoids it. True if any edge went."""
        removed = False
        for u in list(self.succ):
            for w in list(self.succ[u]):
                if u in self.succ[w]:
                    continue
                pred_u = self.pred[u] - self.succ[u]
                succ_w = self.succ[w] - self.pred[w]
                if pred_u <= self.pred[w] or succ_w <= self.succ[u]:
                    self.succ[u].discard(w)
                    self.pred[w].discard(u)
                    removed = True
        return removed

    def take_clique_cores(self) -> list[int]:
        """CORE (Lin & Jou, 2000): a word whose edges are all two-way and whose neighbours all
        define each other lies, with them, in a clique that needs all but one grounded: take its
        neighbours, keep it. Returns the words taken."""
        taken: list[int] = []
        for v in list(self.succ):
            if v not in self.succ:
                continue
            neighbours = self.succ[v]
            if neighbours != self.pred[v] or not neighbours:
                continue
            if all(neighbours - {n} <= self.succ[n] for n in neighbours):
                touched: list[int] = []
                for n in list(neighbours):
                    taken.append(n)
                    self.remove(n, touched)
                self.remove(v, touched)
        return taken

    def _cut(self, edges: list[tuple[int, int]]) -> bool:
        for u, w in edges:
            self.succ[u].discard(w)
            self.pred[w].discard(u)
        return bool(edges)

    def component_labels(self) -> dict[int, int]:
        """The strongly connected component of each node."""
        return _labels_of(list(self.succ), [(u, w) for u, s in self.succ.items() for w in s])

    def reduce_fully(self) -> list[int]:
        """Every rule in turn (the node rules, the component split, PIE, DOME, CORE) until none
        changes anything; the words taken, in the order taken."""
        taken = self.reduce()
        while self.succ:
            changed = self.split_components()
            changed = self.remove_acyclic_edges() or changed
            changed = self.remove_dominated_edges() or changed
            cores = self.take_clique_cores()
            if not changed and not cores:
                break
            taken += cores
            taken += self.reduce()
        return taken


def _labels_of(nodes: list[int], edges: list[tuple[int, int]]) -> dict[int, int]:
    index = {v: i for i, v in enumerate(nodes)}
    labels = component_labels(len(nodes), [(index[u], index[w]) for u, w in edges])
    return dict(zip(nodes, labels, strict=True))


def component_labels(size: int, edges: Sequence[tuple[int, int]]) -> list[int]:
    """The strongly connected component of each of ``size`` nodes (scipy's linear-time search).

    >>> labels = component_labels(3, [(0, 1), (1, 0), (1, 2)])
    >>> labels[0] == labels[1] != labels[2]
    True
    """
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    pairs = np.array(edges, dtype=np.int64).reshape(-1, 2)
    matrix = csr_matrix(
        (np.ones(len(pairs), dtype=np.int8), (pairs[:, 0], pairs[:, 1])), shape=(size, size)
    )
    return connected_components(matrix, directed=True, connection="strong")[1].tolist()
