"""Properties over generated lexicons: every DAG validates, and no input makes kb crash."""

import string

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import kb

NAMES = st.from_regex(r"[A-Z][A-Z0-9_]{0,6}", fullmatch=True)


@st.composite
def dag_lexicons(draw: st.DrawFn) -> tuple[str, list[str], dict[str, list[str]]]:
    """YAML text of a random DAG lexicon, its primitives and its descriptions."""
    names = draw(st.lists(NAMES, min_size=2, max_size=30, unique=True))
    n_primitives = draw(st.integers(min_value=1, max_value=len(names)))
    primitives, defined = names[:n_primitives], names[n_primitives:]
    descriptions: dict[str, list[str]] = {}
    for i, name in enumerate(defined):
        earlier = primitives + defined[:i]  # only earlier words: a DAG by construction
        descriptions[name] = draw(st.lists(st.sampled_from(earlier), min_size=1, max_size=5))
    style = draw(st.sampled_from(["short", "list", "long"]))
    lines = ["primitives:"] + [f"  {p}: push" for p in primitives]
    if defined:
        lines.append("words:")
    for name, words in descriptions.items():
        if style == "short":
            lines.append(f"  {name}: {' and '.join(words)}")
        elif style == "list":
            lines.append(f"  {name}: [{', '.join(words)}]")
        else:
            lines.append(f"  {name}: {{is: [{', '.join(words)}], gloss: a word}}")
    return "\n".join(lines) + "\n", primitives, descriptions


@settings(max_examples=150, deadline=None)
@given(dag_lexicons())
def test_random_dag_lexicons_validate_and_levels_respect_every_edge(lexicon):
    text, primitives, descriptions = lexicon
    base = kb.loads(text)
    assert len(base) == len(primitives) + len(descriptions)
    for level in base.levels:
        assert list(level.words) == sorted(level.words, key=base.index)
    for name, words in descriptions.items():
        assert base.level_of(name) == 1 + max(base.level_of(w) for w in words)
    for name in primitives:
        assert base.level_of(name) == 0
    for name in descriptions:
        expansion = base.expand(name)
        assert set(expansion.sequence) <= set(primitives)
        assert len(expansion.sequence) >= len(descriptions[name])


def flat(descriptions: dict[str, list[str]], name: str) -> list[str]:
    """The oracle: a word's flat expansion by plain recursion over the descriptions."""
    if name not in descriptions:
        return [name]
    return [primitive for word in descriptions[name] for primitive in flat(descriptions, word)]


@settings(max_examples=150, deadline=None)
@given(dag_lexicons(), st.booleans())
def test_counts_sets_trees_and_streams_agree_with_the_flat_expansion(lexicon, reverse):
    text, _, descriptions = lexicon
    base = kb.loads(text)
    names = list(base.names)[::-1] if reverse else list(base.names)  # any order of asking
    for name in names:
        sequence = flat(descriptions, name)
        assert base.expansion_size(name) == len(sequence)
        assert base.primitive_set(name) == tuple(dict.fromkeys(sequence))
        assert list(base.sequence(name)) == sequence
        assert base.expand(name).sequence == tuple(sequence)
        assert base.tree_size(name) == sum(1 for _ in base.tree(name).walk())


YAML_SCALARS = st.one_of(
    st.text(alphabet=string.printable, max_size=12),
    NAMES,
    st.integers(),
    st.booleans(),
    st.none(),
    st.sampled_from(["and", "GRASP and STOP", "is", "~", "NO", "primitives", "words"]),
)
KEYS = st.one_of(NAMES, st.sampled_from(["is", "gloss", "motor"]))
YAML_VALUES = st.recursive(
    YAML_SCALARS,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.dictionaries(KEYS, inner, max_size=4),
    ),
    max_leaves=20,
)
DOCUMENTS = st.dictionaries(
    st.sampled_from(["name", "description", "primitives", "words", "primitive", "GRASP"]),
    YAML_VALUES,
    max_size=4,
).map(lambda doc: yaml.safe_dump(doc, allow_unicode=True))


@st.composite
def mutated_paper_lexicon(draw: st.DrawFn) -> str:
    """The shipped lexicon with a few characters inserted, deleted or replaced."""
    text = kb.default_lexicon().read_text(encoding="utf-8")
    for _ in range(draw(st.integers(min_value=1, max_value=4))):
        at = draw(st.integers(min_value=0, max_value=len(text)))
        cut = draw(st.integers(min_value=0, max_value=5))
        text = text[:at] + draw(st.text(alphabet=string.printable, max_size=5)) + text[at + cut :]
    return text


@settings(max_examples=300, deadline=None)
@given(st.one_of(st.text(max_size=200), DOCUMENTS, mutated_paper_lexicon()))
def test_garbage_never_raises_anything_but_the_librarys_own_error(text):
    try:
        base = kb.loads(text)
    except kb.LexiconError as error:
        assert error.report.errors
        for diagnostic in error.report.errors:
            assert diagnostic.position.line >= 1 and diagnostic.message
    else:
        assert len(base.levels) >= 1
