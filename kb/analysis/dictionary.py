"""The latent structure of a dictionary (Vincent-Lamarre et al., Topics in Cognitive Science 8,
2016): its kernel, core and satellites, a grounding set and the curriculum it induces.

The graph has an edge from each defining word to each word it defines. Definitions:

- **kernel**: what is left after repeatedly removing the words that define no remaining word.
  Every word outside it can be learnt from kernel words by definitions alone, in the reverse
  order of removal; every cycle of definitions lies inside it.
- **core**: the union of the kernel's strongly connected components that no other component
  feeds into (nothing outside them defines any of their words), the paper's definition. Words
  with no definition can only be grounded directly; they, and the kernel words that they alone
  define, are set aside before looking for such components, or each of them would count as a
  component of its own that nothing feeds (as do nine such words of WordNet).
- **satellites**: the rest of the kernel.
- **grounding set**: the words with no definition, plus a minimum feedback vertex set of the
  kernel (``kb.analysis.grounding_set``): once they are grounded, every other word is learnable
  from its definition.
- **curriculum**: the grounding set is level 0 (BG); every other word is one level above the
  highest of its definition's words, as in ``kb levels``.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Iterable
from dataclasses import dataclass

import networkx as nx

from kb.analysis.grounding_set import DEFAULT_TIME_LIMIT, GroundingSet, minimum_grounding_set
from kb.knowledge import Level


@dataclass(frozen=True)
class DictionaryAnalysis:
    """The structure of one dictionary; every word list is in declaration order."""

    name: str
    words: tuple[str, ...]
    definitions: int
    """Definition words in all (edges of the graph)."""
    undefined: tuple[str, ...]
    """Words with no definition (primitives)."""
    kernel: tuple[str, ...]
    core: tuple[str, ...]
    core_components: int
    satellites: tuple[str, ...]
    satellite_components: int
    """Strongly connected components among the satellites (single words included)."""
    component_sizes: tuple[int, ...]
    """Sizes of the kernel's strongly connected components, largest first."""
    grounding_set: GroundingSet
    """The undefined words and a feedback vertex set of the kernel, with its lower bound."""
    curriculum: tuple[Level, ...]
    seconds: dict[str, float]
    """Time each step took: kernel, core, grounding_set, curriculum."""

    @property
    def largest_component(self) -> int:
        """Words in the kernel's largest strongly connected component."""
        return self.component_sizes[0] if self.component_sizes else 0


def analyze_dictionary(
    graph: nx.DiGraph,
    *,
    name: str = "",
    time_limit: float = DEFAULT_TIME_LIMIT,
    exact: bool = True,
) -> DictionaryAnalysis:
    """Kernel, core, satellites, grounding set and curriculum of a dictionary's graph (the one
    ``kb.load_dictionary`` returns); ``time_limit`` and ``exact`` go to
    ``minimum_grounding_set``.

    >>> graph = nx.DiGraph()
    >>> graph.add_nodes_from(["HEN", "EGG", "CHICK", "FARM"])
    >>> graph.add_edges_from([("EGG", "HEN"), ("HEN", "EGG"), ("HEN", "CHICK"), ("EGG", "FARM")])
    >>> found = analyze_dictionary(graph)
    >>> found.kernel, found.core, found.satellites
    (('HEN', 'EGG'), ('HEN', 'EGG'), ())
    >>> found.grounding_set.words, [level.words for level in found.curriculum]
    (('HEN',), [('HEN',), ('EGG', 'CHICK'), ('FARM',)])
    """
    order = {name: i for i, name in enumerate(graph)}
    ordered = order.__getitem__
    seconds: dict[str, float] = {}
    clock = time.monotonic()
    undefined = [name for name in graph if graph.in_degree(name) == 0]
    kernel = _kernel(graph)
    seconds["kernel"] = time.monotonic() - clock

    clock = time.monotonic()
    kernel_graph = nx.DiGraph()
    kernel_graph.add_nodes_from(word for word in graph if word in kernel)
    kernel_graph.add_edges_from((u, v) for u, v in graph.edges if u in kernel and v in kernel)
    components = list(nx.strongly_connected_components(kernel_graph))
    core, core_components = _core(kernel_graph, undefined)
    satellites = kernel - core
    satellite_components = sum(1 for c in components if not c & core)
    seconds["core"] = time.monotonic() - clock

    clock = time.monotonic()
    feedback = minimum_grounding_set(kernel_graph, time_limit=time_limit, exact=exact)
    grounded = sorted(set(undefined) | set(feedback.words), key=ordered)
    extra = len(grounded) - feedback.size
    grounding_set = dataclasses.replace(
        feedback,
        words=tuple(grounded),
        lower_bound=feedback.lower_bound + extra,
        seconds=time.monotonic() - clock,
    )
    seconds["grounding_set"] = grounding_set.seconds

    clock = time.monotonic()
    curriculum = induced_curriculum(graph, grounded)
    seconds["curriculum"] = time.monotonic() - clock
    return DictionaryAnalysis(
        name=name,
        words=tuple(graph),
        definitions=graph.number_of_edges(),
        undefined=tuple(undefined),
        kernel=tuple(sorted(kernel, key=ordered)),
        core=tuple(sorted(core, key=ordered)),
        core_components=core_components,
        satellites=tuple(sorted(satellites, key=ordered)),
        satellite_components=satellite_components,
        component_sizes=tuple(sorted((len(c) for c in components), reverse=True)),
        grounding_set=grounding_set,
        curriculum=curriculum,
        seconds=seconds,
    )


def _kernel(graph: nx.DiGraph) -> set[str]:
    """Repeatedly remove the words that define no remaining word; what is left."""
    defines = dict(graph.out_degree())
    idle = [word for word, count in defines.items() if count == 0]
    removed = set(idle)
    while idle:
        for definer in graph.predecessors(idle.pop()):
            defines[definer] -= 1
            if defines[definer] == 0:
                removed.add(definer)
                idle.append(definer)
    return set(graph) - removed


def _core(kernel_graph: nx.DiGraph, undefined: Iterable[str]) -> tuple[set[str], int]:
    """The union of the components nothing else feeds, once the words without a definition and
    those they alone define are set aside; and how many components that is."""
    outside = set(undefined) & set(kernel_graph)
    pending = dict(kernel_graph.in_degree())
    frontier = list(outside)
    while frontier:
        word = frontier.pop()
        for defined in kernel_graph.successors(word):
            if defined in outside:
                continue
            pending[defined] -= 1
            if pending[defined] == 0:
                outside.add(defined)
                frontier.append(defined)
    rest = kernel_graph.subgraph(set(kernel_graph) - outside)
    condensation = nx.condensation(rest)
    sources = [c for c in condensation if condensation.in_degree(c) == 0]
    members = condensation.graph["mapping"]
    chosen = set(sources)
    core = {word for word, component in members.items() if component in chosen}
    return core, len(sources)


def induced_curriculum(graph: nx.DiGraph, grounded: Iterable[str]) -> tuple[Level, ...]:
    """Levels once ``grounded`` words are grounded directly: they are level 0, and every other
    word is one above the highest level of its definition's words.

    ``grounded`` must contain a word of every cycle and every word without a definition.
    """
    order = {name: i for i, name in enumerate(graph)}
    base = set(grounded)
    cut = nx.DiGraph()
    cut.add_nodes_from(graph)
    cut.add_edges_from((u, v) for u, v in graph.edges if v not in base)
    return tuple(
        Level(index, tuple(sorted(generation, key=order.__getitem__)))
        for index, generation in enumerate(nx.topological_generations(cut))
    )
