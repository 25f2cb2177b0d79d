"""What a word means in primitives: its expansion tree and the flat sequence the robot runs.

A word's expansion can be far larger than its lexicon (``X1: X0 and X0`` … ``X60: X59 and X59``
is 1.2 KB and expands to 2**60 primitives), so nothing here is built flat unless asked: the
size and the distinct primitives come bottom-up from the DAG (``KnowledgeBase``), the tree
shares the node of each sub-word, the sequence is streamed (``leaves``) and is built whole only
under a ceiling, checked before any work.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property
from itertools import islice

from kb.errors import ExpansionTooLongError

MAX_EXPANSION = 1_000_000
"""The default ceiling on a sequence built whole (``Expansion.sequence``): a million
primitives is 8 MB of references and hours of robot time."""


@dataclass(frozen=True, slots=True)
class ExpansionNode:
    """A word and the expansions of its description words (none for a primitive).

    Nodes are shared between trees: the node of KEEP inside ACCEPT is KEEP's own tree.
    """

    word: str
    children: tuple[ExpansionNode, ...] = ()

    def walk(self, max_depth: int | None = None) -> Iterator[tuple[int, ExpansionNode]]:
        """Every node with its depth, in pre-order (left to right), without recursion; with
        ``max_depth``, none deeper than that.

        >>> tree = ExpansionNode("KEEP", (ExpansionNode("GRASP"), ExpansionNode("STOP")))
        >>> [(depth, node.word) for depth, node in tree.walk()]
        [(0, 'KEEP'), (1, 'GRASP'), (1, 'STOP')]
        """
        stack: list[tuple[int, ExpansionNode]] = [(0, self)]
        while stack:
            depth, node = stack.pop()
            yield depth, node
            if max_depth is None or depth < max_depth:
                stack.extend((depth + 1, child) for child in reversed(node.children))

    def leaves(self) -> Iterator[str]:
        """The primitives left to right, streamed: memory grows with the depth, not the size.

        >>> keep = ExpansionNode("KEEP", (ExpansionNode("GRASP"), ExpansionNode("STOP")))
        >>> list(ExpansionNode("TWICE", (keep, keep)).leaves())
        ['GRASP', 'STOP', 'GRASP', 'STOP']
        """
        for _, node in self.walk():
            if not node.children:
                yield node.word


@dataclass(frozen=True)
class Expansion:
    """A word's tree, its size and its distinct primitives; the flat sequence on demand
    (``ACCEPT`` gives ``GRASP STOP SMILE STOP``)."""

    word: str
    tree: ExpansionNode
    size: int
    """Primitives in the flat sequence, repeats kept."""
    tree_size: int
    """Nodes of the tree drawn out, the word itself included."""
    primitives: tuple[str, ...]
    """The distinct primitives in order of first appearance: the network's target set."""
    ceiling: int = MAX_EXPANSION
    """The longest sequence ``sequence`` builds."""

    @cached_property
    def sequence(self) -> tuple[str, ...]:
        """The primitives left to right, repeats kept; ``ExpansionTooLongError`` past the
        ceiling, raised before any is built (``head`` and ``tree.leaves`` have no ceiling)."""
        if self.size > self.ceiling:
            raise ExpansionTooLongError(self.word, self.size, self.ceiling)
        return tuple(self.tree.leaves())

    def head(self, count: int) -> tuple[str, ...]:
        """The first ``count`` primitives of the sequence, however long it is."""
        return tuple(islice(self.tree.leaves(), count))

    def as_json(
        self, limit: int | None = None, *, max_depth: int | None = None
    ) -> dict[str, object]:
        """The expansion as JSON data; the tree is a pre-order list of nodes with their depth
        and parent index, so trees of any depth serialise without recursion.

        ``limit`` caps the nodes of the tree and the primitives of the sequence listed, and
        ``max_depth`` the depth of the tree (``truncated`` says whether either cut; ``size``
        and ``tree_size`` are the whole).
        """
        nodes: list[dict[str, object]] = []
        parents: list[int] = []
        for depth, node in islice(self.tree.walk(max_depth), limit):
            del parents[depth:]
            nodes.append(
                {"word": node.word, "depth": depth, "parent": parents[-1] if parents else None}
            )
            parents.append(len(nodes) - 1)
        sequence = self.head(limit) if limit is not None else self.sequence
        return {
            "word": self.word,
            "size": self.size,
            "tree_size": self.tree_size,
            "truncated": len(sequence) < self.size or len(nodes) < self.tree_size,
            "sequence": list(sequence),
            "primitives": list(self.primitives),
            "tree": nodes,
        }
