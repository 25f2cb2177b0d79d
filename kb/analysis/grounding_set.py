"""A grounding set: words whose direct grounding makes every other word learnable from its
definition, that is a feedback vertex set of the dictionary graph, as small as can be found, with
a proven lower bound.

1. The graph shrinks by the reduction rules (``kb.analysis.reduction``); each keeps a minimum.
2. A **greedy** set on what is left: ground the word on the most definer x defined pairs
   (weighted by the two-word cycles it is on), shrink again, repeat.
3. **Simulated annealing** over topological orderings from the greedy set
   (``kb.analysis.local_search``), for a fixed number of moves from a seed.
4. **Exact redundancy removal** on the whole graph: a word leaves the set when it lies on no
   cycle of the graph without the rest of the set (``kb.analysis.ordering``).
5. The **lower bound**: integer programs over lazily added cycles (``kb.analysis.lower_bound``),
   pruned by the set found. With ``exact`` they run to optimality (or to their budget); a round
   solved to optimality whose solution leaves no cycle proves a minimum.

Every budget is a count of work, so the same graph and budget give the same set and bound on
any machine; the wall-clock ``time_limit`` is only a safety stop, reported when hit.
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Literal

import networkx as nx
import numpy as np

from kb.analysis.local_search import anneal
from kb.analysis.lower_bound import BoundSearch, CyclePrograms
from kb.analysis.ordering import Csr, drop_redundant, topological_order
from kb.analysis.reduction import ShrinkingGraph

Method = Literal["reduction", "exact", "heuristic"]


@dataclass(frozen=True)
class Budget:
    """How much work each stage may do: counts, never times (except the safety stop)."""

    moves: int = 40_000_000
    """Simulated annealing moves, at most."""
    moves_per_word: int = 4_000
    """... and at most this many per word left by the reduction rules (small graphs settle
    sooner)."""
    temperatures: int = 200
    """Temperature steps the moves are spread over."""
    seed: int = 0
    rounds: int = 2
    """Integer programs solved for the lower bound (each adds the cycles the last one left)."""
    nodes: int = 1_000
    """Branch-and-bound nodes per integer program."""
    gap: float = 0.02
    """An integer program stops once its solution is within this fraction of its bound."""
    time_limit: float | None = None
    """Seconds after which the bound's programs stop, whatever their budget (a safety stop)."""

    @classmethod
    def exact(cls, time_limit: float | None = 600.0, **changes: object) -> Budget:
        """The budget of ``--exact``: integer programs to optimality, round after round."""
        return cls(**{"rounds": 200, "nodes": 100_000, "gap": 0.0, "time_limit": time_limit,
                      **changes})  # type: ignore[arg-type]  # fmt: skip


DEFAULT_BUDGET = Budget()


@dataclass(frozen=True)
class GroundingSet:
    """Words to ground directly, and how close to the minimum they are known to be."""

    words: tuple[str, ...]
    """In the graph's node order."""
    lower_bound: int
    """No grounding set of the graph has fewer words."""
    method: Method
    """``reduction`` when the rules alone solved the graph, ``exact`` when the integer program
    proved the set minimum, ``heuristic`` otherwise."""
    reduced_words: int
    """Words left after the reduction rules (what the solvers had to work on)."""
    reduced_edges: int
    taken_by_rules: int
    """Words the reduction rules put in the set."""
    greedy: int
    """Size of the greedy set (rules included)."""
    annealed: int
    """Size after simulated annealing (rules included)."""
    redundant: int
    """Words the exact redundancy removal gave back their definition."""
    rounds: int
    """Integer programs solved for the bound."""
    cycles: int
    """Cycle constraints in the last integer program."""
    bounds: tuple[int, ...] = field(default=())
    """The lower bound after each round (each valid)."""
    hit_time_limit: bool = False
    """The safety stop ended the bound's programs before their budget."""
    budget: Budget = DEFAULT_BUDGET
    seconds: float = 0.0

    @property
    def size(self) -> int:
        return len(self.words)

    @property
    def optimal(self) -> bool:
        return self.lower_bound == self.size


def minimum_grounding_set(
    graph: nx.DiGraph, *, budget: Budget = DEFAULT_BUDGET, exact: bool = False
) -> GroundingSet:
    """A feedback vertex set of ``graph`` (edges from defining word to defined word), as small
    as ``budget`` lets the search make it, with a lower bound; ``exact`` runs the bound's
    integer programs to optimality (``Budget.exact`` unless a budget is given).

    >>> cycle = nx.DiGraph([("EGG", "HEN"), ("HEN", "EGG"), ("HEN", "CHICK"), ("CHICK", "HEN")])
    >>> found = minimum_grounding_set(cycle)
    >>> found.words, found.lower_bound, found.method
    (('HEN',), 1, 'reduction')
    """
    names = list(graph)
    index = {name: i for i, name in enumerate(names)}
    edges = ((index[u], index[v]) for u, v in graph.edges)
    return grounding_set_of(names, edges, budget=budget, exact=exact)


def grounding_set_of(
    names: Sequence[str],
    edges: Iterable[tuple[int, int]],
    *,
    budget: Budget = DEFAULT_BUDGET,
    exact: bool = False,
) -> GroundingSet:
    """``minimum_grounding_set`` of the graph on ``names`` whose edges join their indices."""
    start = time.monotonic()
    if exact and budget == DEFAULT_BUDGET:
        budget = Budget.exact()
    pairs = np.fromiter((v for edge in edges for v in edge), dtype=np.int64).reshape(-1, 2)
    full = ShrinkingGraph(len(names), map(tuple, pairs.tolist()))
    reduced = full.copy()
    taken = reduced.reduce_fully()
    reduced_words, reduced_edges = len(reduced), reduced.edges()
    chosen, greedy, annealed = list(taken), len(taken), len(taken)
    search = BoundSearch()
    if reduced.succ:
        nodes = sorted(reduced.succ)
        local = {v: i for i, v in enumerate(nodes)}
        graph = Csr.of(len(nodes), np.array(
            [(local[u], local[w]) for u in nodes for w in reduced.succ[u]], dtype=np.int64
        ))  # fmt: skip
        first = _greedy(reduced)
        greedy += len(first)
        mask = np.zeros(len(nodes), dtype=bool)
        mask[[local[v] for v in first]] = True
        moves = min(budget.moves, budget.moves_per_word * len(nodes))
        if moves > 0:
            mask = anneal(graph, mask, moves=moves, seed=budget.seed,
                          moves_per_temperature=moves // max(budget.temperatures, 1))  # fmt: skip
        annealed += int(mask.sum())
        search = _bound(graph, mask, budget, start)
        if search.best is not None:
            mask = search.best
        chosen += [nodes[i] for i in np.flatnonzero(mask)]
    whole = Csr.of(len(names), pairs)
    grounded = np.zeros(len(names), dtype=bool)
    grounded[chosen] = True
    if topological_order(whole, grounded) is None:  # pragma: no cover - the rules keep sets valid
        grounded[_repair(full, chosen)] = True
    before = int(grounded.sum())
    grounded = drop_redundant(whole, grounded, np.array(chosen[::-1], dtype=np.int64))
    words = tuple(names[i] for i in np.flatnonzero(grounded))
    lower = len(taken) + search.lower_bound
    method: Method = "heuristic"
    if not reduced.succ:
        method = "reduction"
    elif search.proven:
        method = "exact"
    return GroundingSet(
        words=words,
        lower_bound=min(lower, len(words)) if method != "heuristic" else lower,
        method=method,
        reduced_words=reduced_words,
        reduced_edges=reduced_edges,
        taken_by_rules=len(taken),
        greedy=greedy,
        annealed=annealed,
        redundant=before - len(words),
        rounds=search.integer_rounds,
        cycles=search.cycles,
        bounds=tuple(len(taken) + b for b in search.bounds),
        hit_time_limit=search.hit_time_limit,
        budget=budget,
        seconds=time.monotonic() - start,
    )


def _bound(graph: Csr, best: np.ndarray, budget: Budget, start: float) -> BoundSearch:
    if budget.rounds == 0:
        return BoundSearch()
    deadline = None if budget.time_limit is None else start + budget.time_limit
    programs = CyclePrograms(graph, deadline=deadline)
    programs.integer_rounds(budget.rounds, budget.nodes, budget.gap, best)
    return programs.search


def _score(graph: ShrinkingGraph, v: int) -> int:
    """Definer x defined pairs through ``v``, weighted up by the two-word cycles it is on
    (WordNet: 1.4% fewer words than the pairs alone, 3% fewer than in + out degree)."""
    pred, succ = graph.pred[v], graph.succ[v]
    return (len(pred & succ) + 1) * len(pred) * len(succ)


def _greedy(reduced: ShrinkingGraph) -> list[int]:
    """Ground the best-scoring word, shrink, repeat; the words in the order chosen."""
    graph = reduced.copy()
    chosen: list[int] = []
    heap = [(-_score(graph, v), v) for v in graph.succ]
    heapq.heapify(heap)
    while graph.succ:
        negative, v = heapq.heappop(heap)
        if v not in graph.succ:
            continue
        score = _score(graph, v)
        if -negative != score:
            heapq.heappush(heap, (-score, v))
            continue
        chosen.append(v)
        touched: list[int] = []
        graph.remove(v, touched)
        changed: set[int] = set()
        chosen += graph.reduce(touched, changed)
        for w in changed:
            if w in graph.succ:
                heapq.heappush(heap, (-_score(graph, w), w))
    return chosen


def _repair(graph: ShrinkingGraph, grounded: Sequence[int]) -> list[int]:
    """A greedy set for the cycles ``grounded`` leaves in ``graph``."""
    rest = graph.copy()
    touched: list[int] = []
    for v in grounded:
        if v in rest.succ:
            rest.remove(v, touched)
    extra = rest.reduce(touched)
    return extra + _greedy(rest) if rest.succ else extra
