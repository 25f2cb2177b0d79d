"""The knowledge base: the paper's curriculum, expansion, depth and fan-out figures."""

import pytest

import kb

PRIMITIVES = ("PUSH", "PULL", "GRASP", "RELEASE", "STOP", "SMILE", "FROWN", "NEUTRAL")


@pytest.fixture(scope="module")
def paper() -> kb.KnowledgeBase:
    return kb.load()


def test_the_paper_lexicon_has_its_three_stages(paper):
    assert [(level.name, level.words) for level in paper.levels] == [
        ("BG", PRIMITIVES),
        ("HG1", ("GIVE", "RECEIVE", "KEEP")),
        ("HG2", ("ACCEPT", "REJECT", "PICK")),
    ]
    assert len(paper) == 14
    assert tuple(p.name for p in paper.primitives) == PRIMITIVES


def test_the_papers_own_descriptions(paper):
    assert paper["KEEP"].description == ("GRASP", "STOP")
    assert paper["ACCEPT"].description == ("KEEP", "SMILE", "STOP")


def test_accept_expands_left_to_right_with_repeats(paper):
    expansion = paper.expand("ACCEPT")
    assert expansion.sequence == ("GRASP", "STOP", "SMILE", "STOP")
    assert expansion.primitives == ("GRASP", "STOP", "SMILE")
    assert [(d, n.word) for d, n in expansion.tree.walk()] == [
        (0, "ACCEPT"),
        (1, "KEEP"),
        (2, "GRASP"),
        (2, "STOP"),
        (1, "SMILE"),
        (1, "STOP"),
    ]


def test_every_paper_word_has_its_own_set_of_primitives(paper):
    sets = [frozenset(paper.expand(word).primitives) for word in paper.names]
    assert len(set(sets)) == len(sets)


def test_a_primitive_expands_to_itself(paper):
    assert paper.expand("GRASP").sequence == ("GRASP",)
    assert paper.expand("GRASP").tree.children == ()


def test_levels_have_no_upper_limit():
    lines = ["primitives: {P: push}", "words:", "  W1: P"]
    lines += [f"  W{i}: W{i - 1} and P" for i in range(2, 8)]
    base = kb.loads("\n".join(lines))
    assert [level.name for level in base.levels] == ["BG"] + [f"HG{i}" for i in range(1, 8)]
    assert base.level_of("W7") == 7


def test_a_chain_twenty_thousand_words_deep_expands():
    depth = 20_000
    lines = ["primitives: {P: push, Q: pull}", "words:", "  W1: P and Q"]
    lines += [f"  W{i}: W{i - 1}" for i in range(2, depth + 1)]
    base = kb.loads("\n".join(lines))
    assert base.level_of(f"W{depth}") == depth
    expansion = base.expand(f"W{depth}")
    assert expansion.sequence == ("P", "Q")
    assert sum(1 for _ in expansion.tree.walk()) == depth + 2
    assert len(expansion.as_json()["tree"]) == depth + 2


def test_stats_give_depth_size_and_fan_out(paper):
    assert paper.stats("ACCEPT") == kb.WordStats(
        level=2, expansion_size=4, distinct_primitives=3, dependents=0
    )
    assert paper.stats("GRASP").dependents == 3
    assert paper.dependents("KEEP") == ("ACCEPT", "PICK")
    assert paper.dependents("GRASP", transitive=True) == (
        "GIVE",
        "RECEIVE",
        "KEEP",
        "ACCEPT",
        "REJECT",
        "PICK",
    )


def test_an_unknown_word_suggests_the_closest(paper):
    with pytest.raises(kb.UnknownWordError, match="did you mean 'ACCEPT'"):
        paper.expand("ACEPT")
    assert "ACEPT" not in paper


def test_expansion_json_tree_records_parents(paper):
    tree = paper.expand("ACCEPT").as_json()["tree"]
    assert [(n["word"], n["parent"]) for n in tree] == [
        ("ACCEPT", None),
        ("KEEP", 0),
        ("GRASP", 1),
        ("STOP", 1),
        ("SMILE", 0),
        ("STOP", 0),
    ]
