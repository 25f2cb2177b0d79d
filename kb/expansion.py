"""What a word means in primitives: its expansion tree and the flat sequence the robot runs."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class ExpansionNode:
    """A word and the expansions of its description words (none for a primitive).

    Nodes are shared between trees: the node of KEEP inside ACCEPT is KEEP's own tree.
    """

    word: str
    children: tuple[ExpansionNode, ...] = ()

    def walk(self) -> Iterator[tuple[int, ExpansionNode]]:
        """Every node with its depth, in pre-order (left to right), without recursion.

        >>> tree = ExpansionNode("KEEP", (ExpansionNode("GRASP"), ExpansionNode("STOP")))
        >>> [(depth, node.word) for depth, node in tree.walk()]
        [(0, 'KEEP'), (1, 'GRASP'), (1, 'STOP')]
        """
        stack: list[tuple[int, ExpansionNode]] = [(0, self)]
        while stack:
            depth, node = stack.pop()
            yield depth, node
            stack.extend((depth + 1, child) for child in reversed(node.children))


@dataclass(frozen=True, slots=True)
class Expansion:
    """A word's tree and its primitives left to right, repeats kept (``ACCEPT`` gives
    ``GRASP STOP SMILE STOP``)."""

    word: str
    tree: ExpansionNode
    sequence: tuple[str, ...]

    @property
    def primitives(self) -> tuple[str, ...]:
        """The distinct primitives in order of first appearance: the network's target set."""
        return tuple(dict.fromkeys(self.sequence))

    def as_json(self) -> dict[str, object]:
        """The expansion as JSON data; the tree is a pre-order list of nodes with their depth
        and parent index, so trees of any depth serialise without recursion."""
        nodes: list[dict[str, object]] = []
        parents: list[int] = []
        for depth, node in self.tree.walk():
            del parents[depth:]
            nodes.append(
                {"word": node.word, "depth": depth, "parent": parents[-1] if parents else None}
            )
            parents.append(len(nodes) - 1)
        return {
            "word": self.word,
            "sequence": list(self.sequence),
            "primitives": list(self.primitives),
            "tree": nodes,
        }
