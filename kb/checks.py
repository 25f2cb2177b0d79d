"""The checks that need the whole lexicon: names across files, the graph, motor programs.

Each check is a small function named after what it finds, registered under its code; the
table of codes and their meanings is ``kb.diagnostics.CODES``.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Collection, Iterable, Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property
from itertools import chain, pairwise
from typing import TYPE_CHECKING

from groundwork.listing import abridged
from groundwork.suggest import closest_many
from kb.diagnostics import Diagnostic, Note
from kb.model import Position, Word, WordKind

if TYPE_CHECKING:
    import networkx as nx

MAX_CYCLE_MEMBERS_SHOWN = 12
MAX_SUGGESTIONS = 200
"""Undefined words given a did-you-mean (the first ones, in the files' order)."""


@dataclass(frozen=True)
class Draft:
    """A lexicon being checked: every parsed word, every declared name and the graph so far."""

    words: tuple[Word, ...]
    """Every word that parsed, in declaration order, duplicates included."""
    declared: dict[str, WordKind]
    """Every name declared anywhere, including those whose entry had an error."""
    first: dict[str, Word]
    """The first definition of each name."""
    generations: list[list[str]] | None
    """The graph's topological generations, or None when it has a cycle."""
    motors: frozenset[str] | None
    """Motor programs the robot has, or None to accept any."""
    dictionary: bool
    """Dictionary mode: cycles allowed, no primitives needed."""
    require_motors: bool
    incomplete: bool
    """Some entry had an error, so some words or description words are missing."""

    @cached_property
    def graph(self) -> nx.DiGraph:
        """An edge from each declared description word to the word it describes (built only
        when a check needs it: a lexicon without cycles is checked without it)."""
        return build_graph(self.words, self.declared)

    @cached_property
    def used(self) -> frozenset[str]:
        """Every name some description uses."""
        return frozenset(chain.from_iterable(word.description for word in self.words))

    @cached_property
    def primitives(self) -> list[Word]:
        """The primitives among ``words``, in declaration order."""
        return [word for word in self.words if word.kind is _PRIMITIVE]


Check = Callable[[Draft], Iterator[Diagnostic]]

_PRIMITIVE = WordKind.PRIMITIVE


def duplicate_words(draft: Draft) -> Iterator[Diagnostic]:
    """E005 and E006: a name defined a second time, as the same kind or as the other kind."""
    if len(draft.first) == len(draft.words):  # each name once
        return
    for word in draft.words:
        first = draft.first[word.name]
        if first is word:
            continue
        note = (Note(position=first.position, message=f"{word.name} first defined here"),)
        if first.kind is word.kind:
            yield Diagnostic(
                code="E005",
                position=word.position,
                message=f"{word.name} is defined twice",
                hint="keep one definition and delete or rename the other",
                notes=note,
            )
        else:
            yield Diagnostic(
                code="E006",
                position=word.position,
                message=f"{word.name} is both a primitive and a defined word",
                hint="a word is grounded either by a motor program or by a description, not both",
                notes=note,
            )


def undefined_words(draft: Draft) -> Iterator[Diagnostic]:
    """E004: a description names a word no file declares."""
    undefined = draft.used.difference(draft.declared)  # one set operation for a clean lexicon
    if not undefined:
        return
    missing = [
        (word, index, name)
        for word in draft.words
        if not undefined.isdisjoint(word.description)
        for index, name in enumerate(word.description)
        if name in undefined
    ]
    known = list(draft.declared)
    # A did-you-mean searches every name: for the first few hundred only, so that a file of
    # 200,000 undefined words is reported in seconds, not hours.
    guesses = closest_many([name for _, _, name in missing[:MAX_SUGGESTIONS]], known)
    guesses += [None] * (len(missing) - len(guesses))
    for (word, index, name), guess in zip(missing, guesses, strict=True):
        hint = f"did you mean {guess!r}?" if guess else f"define {name} under primitives: or words:"
        yield Diagnostic(
            code="E004",
            position=word.description_position(index),
            message=f"undefined word {name!r} in description of {word.name}",
            hint=hint,
        )


def cycles(draft: Draft) -> Iterator[Diagnostic]:
    """E008: one diagnostic per group of words that define each other (and per self-reference).

    On plain dictionaries (Tarjan's algorithm, a breadth-first search for the path), not the
    graph: a cycle through a million words is found in seconds.
    """
    if draft.dictionary or draft.generations is not None:
        return
    reading = _reading(draft)
    order = {word.name: i for i, word in enumerate(draft.words)}
    groups = [
        sorted(component, key=order.__getitem__)
        for component in _strongly_connected(reading)
        if len(component) > 1 or component[0] in reading.get(component[0], ())
    ]
    for members in sorted(groups, key=lambda group: order[group[0]]):
        yield _cycle_diagnostic(draft, reading, members)


def _reading(draft: Draft) -> dict[str, dict[str, None]]:
    """Each word's declared description words, in reading order (both definitions' of a word
    defined twice): the graph's edges reversed, "KEEP -> HOLD" when HOLD describes KEEP."""
    reading: dict[str, dict[str, None]] = {}
    for word in draft.words:
        uses = reading.setdefault(word.name, {})
        for used in word.description:
            if used in draft.declared:
                uses[used] = None
    return reading


def _strongly_connected(edges: dict[str, dict[str, None]]) -> Iterator[list[str]]:
    """The strongly connected components of a graph (Tarjan's algorithm, without recursion)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    for root in edges:
        if root in index:
            continue
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        work = [(root, iter(edges[root]))]
        while work:
            node, successors = work[-1]
            for successor in successors:
                if successor not in index:
                    index[successor] = low[successor] = len(index)
                    stack.append(successor)
                    on_stack.add(successor)
                    work.append((successor, iter(edges.get(successor, ()))))
                    break
                if successor in on_stack:
                    low[node] = min(low[node], index[successor])
            else:
                work.pop()
                if work:
                    parent = work[-1][0]
                    low[parent] = min(low[parent], low[node])
                if low[node] == index[node]:
                    component = []
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.append(member)
                        if member == node:
                            break
                    yield component


def _cycle_diagnostic(
    draft: Draft, reading: dict[str, dict[str, None]], members: list[str]
) -> Diagnostic:
    """A cycle through the group's first-declared word, printed in reading order."""
    start = members[0]
    path = _cycle_from(reading, set(members), start)
    notes = []
    for user, used in pairwise(path):
        word = draft.first[user]
        at = (
            word.description_position(word.description.index(used))
            if used in word.description
            else word.position
        )
        notes.append(Note(position=at, message=f"{user} is described by {used}"))
    shown = abridged(path, " -> ", head=6, tail=3)
    message = (
        f"{start} is described by itself: {shown}"
        if len(path) == 2
        else f"cycle of {len(path) - 1:,} words: {shown}"
    )
    if len(members) > len(set(path)):
        listed = ", ".join(members[:MAX_CYCLE_MEMBERS_SHOWN])
        more = "…" if len(members) > MAX_CYCLE_MEMBERS_SHOWN else ""
        message += f" (one of the cycles among {len(members)} words: {listed}{more})"
    return Diagnostic(
        code="E008",
        position=notes[0].position,
        message=message,
        hint="a word cannot be grounded through itself: "
        "describe one of these words by words outside the cycle",
        notes=tuple(notes),
    )


def _cycle_from(reading: dict[str, dict[str, None]], members: set[str], start: str) -> list[str]:
    """The shortest cycle through ``start`` in a strongly connected group of ``reading``: a
    breadth-first search from ``start`` in reading order, which ends where it first comes back
    (the first such path in the descriptions' order)."""
    parent = {start: start}
    frontier = [start]
    while frontier:
        following = []
        for node in frontier:
            for used in reading[node]:
                if used == start:
                    back = []  # the path found, from its end
                    while node != start:
                        back.append(node)
                        node = parent[node]
                    return [start, *reversed(back), start]
                if used in members and used not in parent:
                    parent[used] = node
                    following.append(used)
        frontier = following
    raise AssertionError("a strongly connected group has a cycle through each member")


def motor_programs(draft: Draft) -> Iterator[Diagnostic]:
    """E009 and E016: a primitive's motor program is unknown to the robot, or not given yet."""
    known = sorted(draft.motors) if draft.motors is not None else []
    guesses: dict[str, str | None] = {}  # one search for each unknown name, however often used
    if draft.motors is not None:
        unknown = list(
            dict.fromkeys(
                word.motor
                for word in draft.primitives
                if word.motor is not None and word.motor not in draft.motors
            )
        )
        guesses = dict(zip(unknown, closest_many(unknown, known), strict=True))
    for word in draft.primitives:
        if word.motor is None:
            if draft.require_motors:
                yield Diagnostic(
                    code="E016",
                    position=word.position,
                    message=f"primitive {word.name} has no motor program yet",
                    hint="give the motor program that grounds it (e.g. GRASP: grasp), "
                    "or validate with --no-motors",
                )
        elif word.motor in guesses:
            guess = guesses[word.motor]
            hint = f"did you mean {guess!r}? " if guess else ""
            yield Diagnostic(
                code="E009",
                position=word.position,
                message=f"primitive {word.name}: the robot has no motor program {word.motor!r}",
                hint=f"{hint}the robot has: {', '.join(known)}",
            )


def repeated_words(draft: Draft) -> Iterator[Diagnostic]:
    """W101: the same word twice in one description (the network's target counts it once)."""
    for word in draft.words:
        if len(set(word.description)) == len(word.description):
            continue
        counts = Counter(word.description)
        seen: set[str] = set()
        for index, name in enumerate(word.description):
            if name in seen and counts[name] > 1:
                yield Diagnostic(
                    code="W101",
                    position=word.description_position(index),
                    message=f"{name} appears {counts[name]} times in {word.name}'s description",
                    hint="fine if the robot should do it again; the network's target is the same",
                )
                counts[name] = 0
            seen.add(name)


def unused_primitives(draft: Draft) -> Iterator[Diagnostic]:
    """W102: a primitive no description uses.

    Only when the lexicon has defined words and every entry parsed: a description with an
    error would otherwise make its primitives look unused.
    """
    if draft.incomplete or len(draft.primitives) == len(draft.words):
        return
    for word in draft.primitives:
        if draft.first[word.name] is word and word.name not in draft.used:
            yield Diagnostic(
                code="W102",
                position=word.position,
                message=f"primitive {word.name} is used by no word",
                hint="fine while the lexicon grows; the network still learns it at level BG",
            )


CHECKS: dict[str, Check] = {
    "duplicates": duplicate_words,
    "undefined": undefined_words,
    "cycles": cycles,
    "motors": motor_programs,
    "repeats": repeated_words,
    "unused": unused_primitives,
}


def run_checks(draft: Draft, where: Position) -> list[Diagnostic]:
    """Every lexicon-wide check; ``where`` is the position of the lexicon as a whole."""
    if not draft.declared:
        if draft.incomplete:  # the files' own errors already say why nothing was read
            return []
        return [
            Diagnostic(
                code="E015",
                position=where,
                message="the lexicon defines no words",
                hint="add primitives: and words: sections",
            )
        ]
    return [diagnostic for check in CHECKS.values() for diagnostic in check(draft)]


def generations(words: Sequence[Word], declared: Collection[str]) -> list[list[str]] | None:
    """The graph's topological generations (the levels, unordered), or None if it has a cycle.

    The graph of ``build_graph`` without building it: one pass in declaration order when every
    description uses only words defined before it or not at all (the usual way of writing a
    lexicon, and of one being typed), else Kahn's algorithm on plain dictionaries.

    >>> from kb.model import WordKind
    >>> grasp = Word(name="GRASP", kind=WordKind.PRIMITIVE, file="f", line=1, column=1)
    >>> hold = Word(name="HOLD", kind=WordKind.DEFINED, description=("GRASP",), file="f",
    ...             line=2, column=1)
    >>> generations([grasp, hold], {"GRASP", "HOLD"}), generations([hold, grasp], {"GRASP", "HOLD"})
    ([['GRASP'], ['HOLD']], [['GRASP'], ['HOLD']])
    >>> typo = Word(name="KEEP", kind=WordKind.DEFINED, description=("GRAPS", "HOLD"), file="f",
    ...             line=3, column=1)
    >>> generations([grasp, hold, typo], {"GRASP", "HOLD", "KEEP"})
    [['GRASP'], ['HOLD'], ['KEEP']]
    >>> _kahn([grasp, hold, typo], {"GRASP", "HOLD", "KEEP"})
    [['GRASP'], ['HOLD'], ['KEEP']]
    """
    level: dict[str, int] = {}
    level_of = level.__getitem__
    for word in words:
        if word.name in level:  # defined twice: both definitions' edges count
            return _kahn(words, declared)
        description = word.description
        try:
            level[word.name] = max(map(level_of, description)) + 1 if description else 0
        except KeyError:  # a word not defined at all has no edge; one defined later needs Kahn
            known = [used for used in description if used in declared]
            if not all(used in level for used in known):
                return _kahn(words, declared)
            level[word.name] = max(map(level_of, known)) + 1 if known else 0
    found: list[list[str]] = [[] for _ in range(max(level.values(), default=-1) + 1)]
    for name, index in level.items():
        found[index].append(name)
    return found


def _kahn(words: Iterable[Word], declared: Collection[str]) -> list[list[str]] | None:
    """Topological generations by Kahn's algorithm, or None if there is a cycle."""
    pending: dict[str, set[str]] = {}
    for word in words:
        needs = {used for used in word.description if used in declared}
        if word.name in pending:  # defined twice (E005): both definitions' edges count
            pending[word.name] |= needs
        else:
            pending[word.name] = needs
    users: dict[str, list[str]] = {}
    for name, needs in pending.items():
        for used in needs:
            if used in users:
                users[used].append(name)
            else:
                users[used] = [name]
    for used in users:
        if used not in pending:
            pending[used] = set()
    counts = {name: len(needs) for name, needs in pending.items()}
    current = [name for name, count in counts.items() if not count]
    found: list[list[str]] = []
    placed = 0
    while current:
        found.append(current)
        placed += len(current)
        following = []
        for name in current:
            for user in users.get(name, ()):
                counts[user] -= 1
                if not counts[user]:
                    following.append(user)
        current = following
    return found if placed == len(counts) else None


def build_graph(words: Collection[Word], declared: Collection[str]) -> nx.DiGraph:
    """One node per word (declaration order), an edge from each description word to the word."""
    import networkx as nx

    graph = nx.DiGraph()
    graph.add_nodes_from(word.name for word in words)
    graph.add_edges_from(
        (used, word.name) for word in words for used in word.description if used in declared
    )
    return graph
