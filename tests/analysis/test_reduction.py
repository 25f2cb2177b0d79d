"""The reduction rules keep a minimum: what they take plus a minimum of what they leave is a
minimum of the whole graph (checked by brute force on random graphs)."""

from itertools import combinations

import networkx as nx
import pytest

from kb.analysis.reduction import ShrinkingGraph

from .test_dictionary import random_dictionary


def minimum_feedback_vertex_set(graph: nx.DiGraph) -> set:
    """A smallest set of nodes meeting every cycle, by brute force."""
    nodes = list(graph)
    for size in range(len(nodes) + 1):
        for chosen in combinations(nodes, size):
            if nx.is_directed_acyclic_graph(graph.subgraph(set(nodes) - set(chosen))):
                return set(chosen)
    raise AssertionError("unreachable")


def as_networkx(graph: ShrinkingGraph) -> nx.DiGraph:
    result = nx.DiGraph()
    result.add_nodes_from(graph.succ)
    result.add_edges_from((u, w) for u, succ in graph.succ.items() for w in succ)
    return result


@pytest.mark.parametrize("seed", range(40))
def test_the_rules_keep_a_minimum(seed):
    original = random_dictionary(seed, size=7 + seed % 6, density=0.2 + 0.05 * (seed % 5))
    index = {name: i for i, name in enumerate(original)}
    graph = ShrinkingGraph(len(index), ((index[u], index[v]) for u, v in original.edges))
    whole = as_networkx(graph)
    taken = graph.reduce_fully()
    left = minimum_feedback_vertex_set(as_networkx(graph))
    assert len(set(taken)) == len(taken)
    assert len(taken) + len(left) == len(minimum_feedback_vertex_set(whole))
    # what the rules took, plus a minimum of what they left, breaks every cycle of the whole
    assert nx.is_directed_acyclic_graph(whole.subgraph(set(whole) - set(taken) - left))
