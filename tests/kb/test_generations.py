"""The levels' one-pass fast path and Kahn's algorithm agree on every lexicon, typos included."""

import itertools
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kb.checks import _cycle_from, _kahn, _strongly_connected, generations
from kb.load import check_parsed
from kb.model import Word, WordKind
from kb.source import parse_text


def lexicon(seed: int) -> tuple[list[Word], set[str]]:
    """Words over 4 levels in declaration order or shuffled, some descriptions naming a word
    no one defines (as while typing), some names defined twice."""
    rng = random.Random(seed)
    names = [f"W{i}" for i in range(40)]
    words = [Word(name=n, kind=WordKind.PRIMITIVE, file="f", line=1, column=1) for n in names[:8]]
    for index, name in enumerate(names[8:], start=8):
        used = rng.sample(names[:index], rng.randint(1, 3))
        if rng.random() < 0.2:
            used.append(f"TYPO{index}")
        words.append(
            Word(name=name, kind=WordKind.DEFINED, description=tuple(used), file="f", line=1,
                 column=1)
        )  # fmt: skip
    if seed % 3 == 1:
        rng.shuffle(words)
    if seed % 3 == 2:
        words.append(words[rng.randrange(len(words))])
    return words, set(names)


def normal(found: list[list[str]] | None) -> list[list[str]] | None:
    return None if found is None else [sorted(level) for level in found]


@pytest.mark.parametrize("seed", range(60))
def test_fast_path_and_kahn_give_the_same_levels(seed):
    words, declared = lexicon(seed)
    assert normal(generations(words, declared)) == normal(_kahn(words, declared))


@settings(max_examples=300, deadline=None, derandomize=True)
@given(
    st.integers(min_value=1, max_value=14).flatmap(
        lambda n: st.lists(
            st.lists(st.integers(min_value=0, max_value=n - 1), max_size=4), min_size=n, max_size=n
        )
    )
)
def test_cycles_are_networkx_strongly_connected_components_each_with_a_shortest_cycle(uses):
    """E008 finds its groups without networkx: the same groups, and a shortest cycle in each."""
    import networkx as nx

    reading = {f"W{i}": dict.fromkeys(f"W{j}" for j in used) for i, used in enumerate(uses)}
    graph = nx.DiGraph([(user, used) for user, useds in reading.items() for used in useds])
    graph.add_nodes_from(reading)
    found = sorted(sorted(group) for group in _strongly_connected(reading))
    assert found == sorted(sorted(group) for group in nx.strongly_connected_components(graph))
    for group in found:
        start = group[0]
        if len(group) == 1 and start not in reading[start]:
            continue
        path = _cycle_from(reading, set(group), start)
        assert path[0] == path[-1] == start
        assert all(used in reading[user] for user, used in itertools.pairwise(path))
        shortest = min(
            len(nx.shortest_path(graph, successor, start))
            for successor in reading[start]
            if successor in group
        )
        assert len(path) == shortest + 1


def test_a_cycle_beside_a_word_whose_entry_failed_is_reported_with_it():
    """C is declared but has no word (its entry is an error): it is on no cycle."""
    text = "primitives: {P: grasp}\nwords:\n  A: B and C\n  B: A and P\n  C: []\n"
    report = check_parsed([parse_text(text, "x.yaml")]).report
    assert sorted(d.code for d in report.errors) == ["E008", "E010"]
    (cycle,) = [d for d in report.errors if d.code == "E008"]
    assert cycle.message == "cycle of 2 words: A -> B -> A"
