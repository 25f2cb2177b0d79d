"""The knowledge base: a valid lexicon as a DAG, its curriculum levels and its expansions."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property
from itertools import chain

import networkx as nx

from groundwork.suggest import closest
from kb.errors import UnknownWordError
from kb.expansion import Expansion, ExpansionNode
from kb.model import Lexicon, Word
from kb.performance import paused_gc


def level_name(index: int) -> str:
    """``BG`` for level 0 (basic grounding), ``HG1``, ``HG2``, … above it.

    >>> [level_name(i) for i in range(3)]
    ['BG', 'HG1', 'HG2']
    """
    return "BG" if index == 0 else f"HG{index}"


@dataclass(frozen=True, slots=True)
class Level:
    """One stage of the curriculum: its index (0 is BG) and its words in declaration order."""

    index: int
    words: tuple[str, ...]

    @property
    def name(self) -> str:
        return level_name(self.index)


@dataclass(frozen=True, slots=True)
class WordStats:
    """How deep a word's grounding goes and how much rests on it."""

    level: int
    """Grounding depth: 0 for a primitive, 1 + the highest level in the description otherwise."""
    expansion_size: int
    """Primitives in the flat expansion, repeats kept."""
    distinct_primitives: int
    """Different primitives the expansion reaches (the active units of the network's target)."""
    dependents: int
    """Words whose description names this word directly."""


class KnowledgeBase:
    """A lexicon that passed validation, with its dependency DAG.

    Build one with ``kb.load`` or ``kb.loads``, which validate first.

    >>> import kb
    >>> base = kb.loads('''
    ... primitives: {GRASP: grasp, STOP: stop, SMILE: smile}
    ... words:
    ...   KEEP: GRASP and STOP
    ...   ACCEPT: KEEP and SMILE and STOP
    ... ''')
    >>> [(level.name, level.words) for level in base.levels]
    [('BG', ('GRASP', 'STOP', 'SMILE')), ('HG1', ('KEEP',)), ('HG2', ('ACCEPT',))]
    >>> base.expand("ACCEPT").sequence
    ('GRASP', 'STOP', 'SMILE', 'STOP')
    """

    def __init__(
        self, lexicon: Lexicon, graph: nx.DiGraph, generations: list[list[str]] | None = None
    ) -> None:
        self.lexicon = lexicon
        self.graph = graph
        """An edge from each description word to the word it describes ("GRASP grounds KEEP")."""
        self._generations = generations
        self._words = {word.name: word for word in lexicon.words}
        self._index = {name: i for i, name in enumerate(self._words)}
        self._expansions: dict[str, Expansion] = {}

    # -- words ---------------------------------------------------------------------------------

    @property
    def words(self) -> tuple[Word, ...]:
        """Every word in declaration order (the network's input units)."""
        return self.lexicon.words

    @cached_property
    def names(self) -> tuple[str, ...]:
        return tuple(self._words)

    @cached_property
    def primitives(self) -> tuple[Word, ...]:
        """The directly grounded words in declaration order (the network's output units)."""
        return tuple(word for word in self.words if word.is_primitive)

    @cached_property
    def defined(self) -> tuple[Word, ...]:
        return tuple(word for word in self.words if not word.is_primitive)

    @property
    def content_hash(self) -> str:
        return self.lexicon.content_hash

    def __len__(self) -> int:
        return len(self._words)

    def __iter__(self) -> Iterator[Word]:
        return iter(self.words)

    def __contains__(self, name: object) -> bool:
        return name in self._words

    def __getitem__(self, name: str) -> Word:
        try:
            return self._words[name]
        except KeyError:
            raise self.unknown(name) from None

    def unknown(self, name: str) -> UnknownWordError:
        """The error for a name not in the lexicon, with the closest one that is."""
        guess = closest(name, self.names)
        return UnknownWordError(name, (guess,) if guess else ())

    def index(self, name: str) -> int:
        """The word's place in declaration order."""
        self[name]
        return self._index[name]

    # -- curriculum ----------------------------------------------------------------------------

    @cached_property
    def levels(self) -> tuple[Level, ...]:
        """The curriculum: level 0 (BG) holds the primitives, level k the words whose deepest
        description word is at level k - 1; declaration order within a level."""
        generations = self._generations or nx.topological_generations(self.graph)
        return tuple(
            Level(index, tuple(sorted(generation, key=self._index.__getitem__)))
            for index, generation in enumerate(generations)
        )

    @cached_property
    def _level_of(self) -> dict[str, int]:
        return {name: level.index for level in self.levels for name in level.words}

    def level_of(self, name: str) -> int:
        self[name]
        return self._level_of[name]

    # -- expansion -----------------------------------------------------------------------------

    def expand(self, name: str) -> Expansion:
        """The word's expansion tree and primitive sequence.

        Iterative, memoised over the whole base: any depth works and shared sub-words are
        expanded once.
        """
        self[name]
        memo = self._expansions
        stack = [name]
        while stack:
            current = stack[-1]
            if current in memo:
                stack.pop()
                continue
            word = self._words[current]
            pending = [used for used in word.description if used not in memo]
            if pending:
                stack.extend(pending)
                continue
            stack.pop()
            parts = [memo[used] for used in word.description]
            memo[current] = Expansion(
                word=current,
                tree=ExpansionNode(current, tuple(part.tree for part in parts)),
                sequence=(current,)
                if word.is_primitive
                else tuple(chain.from_iterable(part.sequence for part in parts)),
            )
        return memo[name]

    def expansions(self) -> dict[str, Expansion]:
        """Every word's expansion, in declaration order: ``expand`` for all words in one pass.

        Works level by level (so each description word is ready when needed), with the cyclic
        garbage collector paused: a 100,000-word lexicon expands in about a second.
        """
        with paused_gc():
            for level in self.levels:
                for name in level.words:
                    self.expand(name)
        return {name: self._expansions[name] for name in self.names}

    # -- figures for the analysis --------------------------------------------------------------

    def stats(self, name: str) -> WordStats:
        """Level, expansion size, distinct primitives and direct dependents of one word."""
        expansion = self.expand(name)
        return WordStats(
            level=self.level_of(name),
            expansion_size=len(expansion.sequence),
            distinct_primitives=len(set(expansion.sequence)),
            dependents=self.graph.out_degree(name),
        )

    def dependents(self, name: str, *, transitive: bool = False) -> tuple[str, ...]:
        """Words that use this one in their description (directly, or through other words),
        in declaration order."""
        self[name]
        found = nx.descendants(self.graph, name) if transitive else self.graph.successors(name)
        return tuple(sorted(found, key=self._index.__getitem__))
