"""A grounding set: words whose direct grounding makes every other word learnable from its
definition, that is a feedback vertex set of the dictionary graph, as small as can be found.

The graph first shrinks by the reduction rules (``kb.analysis.reduction``). What is left goes to
two solvers, both within one time budget:

- a **greedy** heuristic: ground the word on the most definer x defined pairs (weighted by the
  two-word cycles it is on), shrink again, repeat; then give back a definition to every chosen
  word no cycle needs;
- an **exact** integer program (scipy's HiGHS ``milp``): minimise the grounded words subject to
  one constraint per cycle, "ground at least one of its words". There are far too many cycles to
  list, so it starts from a shortest cycle through each word and adds the cycles its solution
  leaves, until a solution leaves none: that solution is a minimum.

Each program solved over some of the cycles is a relaxation, so its optimum (or, when the budget
runs out, HiGHS's dual bound) is a lower bound on the minimum; the smaller of the greedy set and
the exact solver's best set, repaired to break every cycle, is the answer.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Literal

import networkx as nx
import numpy as np

from kb.analysis.cycles import Cycle, cycles_left, drop_redundant, shortest_cycle
from kb.analysis.reduction import ShrinkingGraph

DEFAULT_TIME_LIMIT = 20.0
"""Seconds the exact solver may take before the best set found so far is returned."""
CYCLES_PER_ROUND = 20_000
"""Most cycles added to the integer program at once."""

PACKING_CYCLE_LENGTH = 6
"""Longest cycle the lower bound's packing looks for (longer searches cost more than they add)."""

Method = Literal["reduction", "exact", "heuristic"]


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
    """Words the self-loop rule put in the set."""
    rounds: int
    """Integer programs solved."""
    cycles: int
    """Cycle constraints in the last integer program."""
    seconds: float

    @property
    def size(self) -> int:
        return len(self.words)

    @property
    def optimal(self) -> bool:
        return self.lower_bound == self.size


def minimum_grounding_set(
    graph: nx.DiGraph, *, time_limit: float = DEFAULT_TIME_LIMIT, exact: bool = True
) -> GroundingSet:
    """A feedback vertex set of ``graph`` (edges from defining word to defined word).

    ``exact`` False, or a ``time_limit`` of 0, runs only the reduction rules and the greedy
    heuristic (deterministic); otherwise the integer program runs for at most ``time_limit``
    seconds after them, and the result is proven minimum if it finishes.

    >>> cycle = nx.DiGraph([("EGG", "HEN"), ("HEN", "EGG"), ("HEN", "CHICK"), ("CHICK", "HEN")])
    >>> found = minimum_grounding_set(cycle)
    >>> found.words, found.lower_bound, found.method
    (('HEN',), 1, 'reduction')
    """
    names = list(graph)
    index = {name: i for i, name in enumerate(names)}
    edges = ((index[u], index[v]) for u, v in graph.edges)
    return grounding_set_of(names, edges, time_limit=time_limit, exact=exact)


def grounding_set_of(
    names: Sequence[str],
    edges: Iterable[tuple[int, int]],
    *,
    time_limit: float = DEFAULT_TIME_LIMIT,
    exact: bool = True,
) -> GroundingSet:
    """``minimum_grounding_set`` of the graph on ``names`` whose edges join their indices."""
    start = time.monotonic()
    full = ShrinkingGraph(len(names), edges)
    reduced = full.copy()
    taken = reduced.reduce_fully()
    reduced_words, reduced_edges = len(reduced), reduced.edges()
    lower, rounds, cycles = len(taken), 0, 0
    method: Method = "reduction"
    chosen = taken
    if reduced.succ:
        best = _greedy(reduced)
        method = "heuristic"
        remaining = time_limit - (time.monotonic() - start)
        if exact and remaining > 0:
            search = _ExactSearch(reduced, deadline=time.monotonic() + remaining)
            search.run()
            rounds, cycles = search.rounds, search.constraints
            if search.proven is not None:
                best, method = search.proven, "exact"
            else:
                repaired = _repair(reduced, search.incumbent)
                best = repaired if len(repaired) < len(best) else best
            lower += max(search.lower_bound, 0)
        chosen = taken + best
    if method != "exact":
        chosen = drop_redundant(full, chosen)
    if method == "heuristic":
        lower = max(lower, len(taken) + _packing_bound(reduced))
    ordered = tuple(names[i] for i in sorted(chosen))
    return GroundingSet(
        words=ordered,
        lower_bound=len(ordered) if method != "heuristic" else min(lower, len(ordered)),
        method=method,
        reduced_words=reduced_words,
        reduced_edges=reduced_edges,
        taken_by_rules=len(taken),
        rounds=rounds,
        cycles=cycles,
        seconds=time.monotonic() - start,
    )


def _score(graph: ShrinkingGraph, v: int) -> int:
    """Definer x defined pairs through ``v``, weighted up by the two-word cycles it is on
    (WordNet: 1.4% fewer words than the pairs alone, 3% fewer than in + out degree)."""
    pred, succ = graph.pred[v], graph.succ[v]
    return (len(pred & succ) + 1) * len(pred) * len(succ)


def _greedy(reduced: ShrinkingGraph) -> list[int]:
    """Ground the best-scoring word, shrink, repeat; then drop the redundant words."""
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
    return drop_redundant(reduced, chosen)


def _repair(reduced: ShrinkingGraph, grounded: Sequence[int]) -> list[int]:
    """``grounded`` plus a greedy set for the cycles it leaves, redundant words dropped."""
    rest = reduced.copy()
    touched: list[int] = []
    for v in grounded:
        if v in rest.succ:
            rest.remove(v, touched)
    extra = rest.reduce(touched)
    if rest.succ:
        extra += _greedy(rest)
    return drop_redundant(reduced, [*grounded, *extra])


def _packing_bound(graph: ShrinkingGraph) -> int:
    """Disjoint cycles each need a grounded word of their own: a greedy packing of short ones."""
    used: set[int] = set()
    count = 0
    for v in sorted(graph.succ):
        if v in used:
            continue
        cycle = shortest_cycle(graph, v, used, PACKING_CYCLE_LENGTH)
        if cycle is not None:
            used.update(cycle)
            count += 1
    return count


class _ExactSearch:
    """The integer program over a growing pool of cycles (lazily added constraints)."""

    def __init__(self, graph: ShrinkingGraph, deadline: float) -> None:
        self.graph = graph
        self.deadline = deadline
        self.nodes = sorted(graph.succ)
        self.column = {v: i for i, v in enumerate(self.nodes)}
        self.pool: dict[frozenset[int], Cycle] = {}
        self.lower_bound = 0
        self.incumbent: list[int] = []
        self.proven: list[int] | None = None
        self.rounds = 0
        self.constraints = 0

    def run(self) -> None:
        first = (shortest_cycle(self.graph, v) for v in self.nodes)
        self._add(cycle for cycle in first if cycle is not None)
        while time.monotonic() < self.deadline:
            solution, optimal = self._solve()
            if solution is None:
                return
            self.incumbent = solution
            if not optimal:
                return
            left = cycles_left(self.graph, solution, CYCLES_PER_ROUND)
            if not left:
                self.proven = solution
                return
            self._add(left)

    def _add(self, cycles: Iterable[Cycle]) -> None:
        for cycle in cycles:
            self.pool.setdefault(frozenset(cycle), cycle)

    def _solve(self) -> tuple[list[int] | None, bool]:
        """Solve over the pool; return the solution and whether HiGHS proved it optimal."""
        from scipy.optimize import Bounds, LinearConstraint, milp
        from scipy.sparse import csr_matrix

        cycles = list(self.pool.values())
        lengths = [len(cycle) for cycle in cycles]
        rows = np.repeat(np.arange(len(cycles)), lengths)
        cols = np.fromiter((self.column[v] for c in cycles for v in c), dtype=np.int64)
        matrix = csr_matrix(
            (np.ones(len(cols)), (rows, cols)), shape=(len(cycles), len(self.nodes))
        )
        remaining = self.deadline - time.monotonic()
        if remaining <= 0:
            return None, False
        result = milp(
            np.ones(len(self.nodes)),
            constraints=LinearConstraint(matrix, lb=1, ub=np.inf),
            integrality=np.ones(len(self.nodes)),
            bounds=Bounds(0, 1),
            options={"time_limit": remaining, "disp": False},
        )
        self.rounds += 1
        self.constraints = len(cycles)
        bound = getattr(result, "mip_dual_bound", None)
        if result.status == 0:
            bound = result.fun
        if bound is not None and np.isfinite(bound):
            self.lower_bound = max(self.lower_bound, math.ceil(bound - 1e-6))
        if result.x is None:
            return None, False
        solution = [self.nodes[i] for i in np.flatnonzero(result.x > 0.5)]
        return solution, result.status == 0
