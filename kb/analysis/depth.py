"""Grounding depth of a lexicon (a DAG): how deep each word's grounding goes, what it rests on
and how much rests on it.

Everything is counted, never expanded: a word's primitive multiset and tree size are sums over
its description, computed once per word in curriculum order, so a lexicon whose expansions would
run to millions of primitives is analysed as fast as a small one.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from statistics import fmean

from kb.knowledge import KnowledgeBase, level_name


@dataclass(frozen=True)
class WordDepth:
    """One word's grounding."""

    word: str
    level: int
    """Grounding depth: 0 for a primitive (BG), k for HGk."""
    primitives: tuple[str, ...]
    """The distinct primitives it is grounded in, in order of first appearance (its target)."""
    multiset: Mapping[str, int]
    """How many times each primitive occurs in its flat expansion."""
    expansion_size: int
    """Primitives in the flat expansion, repeats kept (what the robot runs)."""
    tree_size: int
    """Nodes of the expansion tree, the word itself included."""
    fan_in: int
    """Distinct words in its description."""
    dependents: int
    """Words whose description names it."""
    transitive_dependents: int
    """Words whose grounding goes through it."""


@dataclass(frozen=True)
class LevelSummary:
    """One curriculum level in figures."""

    index: int
    words: int
    mean_expansion: float
    max_expansion: int
    mean_tree_size: float
    mean_fan_in: float

    @property
    def name(self) -> str:
        return level_name(self.index)


@dataclass(frozen=True)
class PrimitiveReach:
    """How much of the lexicon a primitive carries."""

    primitive: str
    words: int
    """Defined words whose grounding reaches it."""
    share: float
    """Those words as a share of all defined words (0 when there are none)."""


@dataclass(frozen=True)
class LexiconAnalysis:
    """The grounding depth of every word, level and primitive of a lexicon."""

    name: str
    content_hash: str
    words: tuple[WordDepth, ...]
    """In declaration order."""
    levels: tuple[LevelSummary, ...]
    reach: tuple[PrimitiveReach, ...]
    """Most-reaching primitive first (declaration order among equals)."""
    indistinguishable: tuple[tuple[str, ...], ...]
    """Groups of words grounded in the same set of primitives: the network's targets for them
    are identical, so it cannot tell them apart."""


def analyze_lexicon(base: KnowledgeBase) -> LexiconAnalysis:
    """Depth, expansion, dependents and primitive reach of every word of ``base``.

    >>> import kb
    >>> analysis = analyze_lexicon(kb.load())
    >>> accept = next(word for word in analysis.words if word.word == "ACCEPT")
    >>> accept.level, accept.primitives, dict(accept.multiset), accept.tree_size
    (2, ('GRASP', 'STOP', 'SMILE'), {'GRASP': 1, 'STOP': 2, 'SMILE': 1}, 6)
    >>> [(level.name, level.words) for level in analysis.levels]
    [('BG', 8), ('HG1', 3), ('HG2', 3)]
    """
    multisets: dict[str, dict[str, int]] = {}
    tree_sizes: dict[str, int] = {}
    for level in base.levels:
        for name in level.words:
            word = base[name]
            if word.is_primitive:
                multisets[name] = {name: 1}
                tree_sizes[name] = 1
                continue
            counts: dict[str, int] = {}
            for used in word.description:
                for primitive, count in multisets[used].items():
                    counts[primitive] = counts.get(primitive, 0) + count
            multisets[name] = counts
            tree_sizes[name] = 1 + sum(tree_sizes[used] for used in word.description)
    below = _transitive_dependents(base)
    words = tuple(
        WordDepth(
            word=word.name,
            level=base.level_of(word.name),
            primitives=tuple(multisets[word.name]),
            multiset=multisets[word.name],
            expansion_size=sum(multisets[word.name].values()),
            tree_size=tree_sizes[word.name],
            fan_in=len(set(word.description)),
            dependents=base.graph.out_degree(word.name),
            transitive_dependents=below[word.name],
        )
        for word in base.words
    )
    return LexiconAnalysis(
        name=base.lexicon.name,
        content_hash=base.content_hash,
        words=words,
        levels=_levels(base, {w.word: w for w in words}),
        reach=_reach(base, below),
        indistinguishable=_indistinguishable(words),
    )


def _transitive_dependents(base: KnowledgeBase) -> dict[str, int]:
    """Per word, how many words lie above it; one bit set per word, merged top level down."""
    bit = {name: 1 << i for i, name in enumerate(base.names)}
    above: dict[str, int] = {}
    for level in reversed(base.levels):
        for name in level.words:
            mask = 0
            for user in base.graph.successors(name):
                mask |= bit[user] | above[user]
            above[name] = mask
    return {name: mask.bit_count() for name, mask in above.items()}


def _levels(base: KnowledgeBase, depth: dict[str, WordDepth]) -> tuple[LevelSummary, ...]:
    summaries = []
    for level in base.levels:
        members = [depth[name] for name in level.words]
        summaries.append(
            LevelSummary(
                index=level.index,
                words=len(members),
                mean_expansion=fmean(w.expansion_size for w in members),
                max_expansion=max(w.expansion_size for w in members),
                mean_tree_size=fmean(w.tree_size for w in members),
                mean_fan_in=fmean(w.fan_in for w in members),
            )
        )
    return tuple(summaries)


def _reach(base: KnowledgeBase, below: dict[str, int]) -> tuple[PrimitiveReach, ...]:
    defined = len(base.defined)
    reach = [
        PrimitiveReach(
            primitive=word.name,
            words=below[word.name],
            share=below[word.name] / defined if defined else 0.0,
        )
        for word in base.primitives
    ]
    return tuple(sorted(reach, key=lambda r: -r.words))


def _indistinguishable(words: tuple[WordDepth, ...]) -> tuple[tuple[str, ...], ...]:
    groups: dict[frozenset[str], list[str]] = {}
    for word in words:
        groups.setdefault(frozenset(word.primitives), []).append(word.word)
    return tuple(tuple(group) for group in groups.values() if len(group) > 1)
