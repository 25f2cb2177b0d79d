"""Grounding depth of DAG lexicons, checked against the knowledge base's own expansions."""

from collections import Counter

import networkx as nx
import numpy as np
import pytest

import kb
from kb.analysis.depth import analyze_lexicon


def random_lexicon(seed: int, primitives: int = 6, defined: int = 30) -> str:
    """A lexicon whose every word is described by 1-4 earlier words, repeats allowed."""
    rng = np.random.default_rng(seed)
    names = [f"P{i}" for i in range(primitives)]
    lines = ["primitives:", *(f"  {name}: ~" for name in names), "words:"]
    for i in range(defined):
        description = rng.choice(names, size=rng.integers(1, 5))
        lines.append(f"  W{i}: [{', '.join(description)}]")
        names.append(f"W{i}")
    return "\n".join(lines) + "\n"


def by_word(analysis):
    return {word.word: word for word in analysis.words}


@pytest.mark.parametrize("seed", [None, 0, 1, 2])
def test_figures_match_the_expansions_and_the_graph(seed):
    base = kb.load() if seed is None else kb.loads(random_lexicon(seed), require_motors=False)
    words = by_word(analyze_lexicon(base))
    for word in base.words:
        expansion = base.expand(word.name)
        depth = words[word.name]
        assert depth.level == base.level_of(word.name)
        assert depth.primitives == expansion.primitives
        assert depth.distinct_primitives == len(expansion.primitives)
        assert dict(depth.multiset) == Counter(expansion.sequence)
        assert depth.expansion_size == len(expansion.sequence)
        assert depth.tree_size == sum(1 for _ in expansion.tree.walk())
        assert depth.fan_in == len(set(word.description))
        assert depth.dependents == len(base.dependents(word.name))
        assert depth.transitive_dependents == len(nx.descendants(base.graph, word.name))


def test_the_paper_lexicon_by_level_and_primitive():
    analysis = analyze_lexicon(kb.load())
    levels = [(lv.name, lv.words, lv.max_expansion) for lv in analysis.levels]
    assert levels == [("BG", 8, 1), ("HG1", 3, 3), ("HG2", 3, 4)]
    assert analysis.levels[1].mean_expansion == pytest.approx((3 + 3 + 2) / 3)
    assert analysis.levels[1].mean_fan_in == pytest.approx((3 + 3 + 2) / 3)
    # GRASP is in every defined word's grounding; SMILE only in ACCEPT's
    reach = {r.primitive: (r.words, r.share) for r in analysis.reach}
    assert reach["GRASP"] == (6, 1.0)
    assert reach["SMILE"] == (1, pytest.approx(1 / 6))
    assert analysis.reach[0].primitive == "GRASP"
    assert analysis.indistinguishable == ()


def test_words_grounded_in_the_same_primitives_are_reported():
    base = kb.loads(
        "primitives: {GRASP: ~, STOP: ~, PUSH: ~}\n"
        "words:\n  KEEP: GRASP and STOP\n  HOLD: STOP and GRASP and STOP\n  SHOVE: PUSH\n",
        require_motors=False,
    )
    # groups in declaration order of their first word
    assert analyze_lexicon(base).indistinguishable == (("PUSH", "SHOVE"), ("KEEP", "HOLD"))


def test_a_deep_lexicon_is_counted_not_expanded():
    lines = ["primitives: {GRASP: ~}", "words:", "  W1: [GRASP, GRASP]"]
    lines += [f"  W{i}: [W{i - 1}, W{i - 1}]" for i in range(2, 301)]
    base = kb.loads("\n".join(lines) + "\n", require_motors=False)
    top = by_word(analyze_lexicon(base))["W300"]
    assert top.level == 300
    assert top.expansion_size == 2**300
    assert top.tree_size == 2**301 - 1
    assert dict(top.multiset) == {"GRASP": 2**300}
