"""Bounded work: expansions are counted from the DAG, never flattened unless asked, and then
only under a ceiling; hostile lexicons end in a diagnostic, never a hang or a MemoryError."""

import os
import time

import pytest

import kb
from groundwork.cli import cli


def doubling(levels: int = 60) -> str:
    """X1: X0 and X0, ..., a 1.2 KB lexicon whose top word expands to 2**60 primitives."""
    lines = ["primitives:", "  X0: grasp", "words:"]
    lines += [f"  X{i}: X{i - 1} and X{i - 1}" for i in range(1, levels + 1)]
    return "\n".join(lines) + "\n"


def chain(depth: int) -> str:
    """C1: C0 and C0, C2: C1 and C0, ...: a tree as deep as the lexicon is long."""
    lines = ["primitives:", "  C0: grasp", "words:", "  C1: C0 and C0"]
    lines += [f"  C{i}: C{i - 1} and C0" for i in range(2, depth + 1)]
    return "\n".join(lines) + "\n"


def test_sizes_and_primitive_sets_come_from_the_dag_exactly():
    base = kb.loads(doubling())
    assert base.expansion_size("X60") == 2**60
    assert base.tree_size("X60") == 2**61 - 1
    assert base.primitive_set("X60") == ("X0",)
    expansion = base.expand("X60")
    assert (expansion.size, expansion.primitives) == (2**60, ("X0",))
    assert expansion.head(3) == ("X0", "X0", "X0")
    assert base.stats("X60").expansion_size == 2**60


def test_a_sequence_past_the_ceiling_is_refused_before_any_work():
    base = kb.loads(doubling())
    start = time.perf_counter()
    with pytest.raises(kb.ExpansionTooLongError) as caught:
        _ = base.expand("X60").sequence
    assert time.perf_counter() - start < 1
    message = str(caught.value)
    assert "X60" in message and "1,152,921,504,606,846,976" in message
    assert caught.value.exit_code == 1


def test_the_ceiling_is_configurable():
    base = kb.loads(doubling(12), max_expansion=4096)
    assert len(base.expand("X12").sequence) == 4096
    with pytest.raises(kb.ExpansionTooLongError):
        _ = base.expand("X12", max_length=100).sequence
    small = kb.loads(doubling(12), max_expansion=10)
    assert small.expand("X3").sequence == ("X0",) * 8
    with pytest.raises(kb.ExpansionTooLongError, match="X4 is 16 primitives long"):
        _ = small.expand("X4").sequence


def test_the_sequence_streams_in_order():
    base = kb.loads("primitives: {A: grasp, B: stop}\nwords: {K: A and B, L: K and B and K}\n")
    assert list(base.sequence("L")) == ["A", "B", "B", "A", "B"]
    assert base.expand("L").sequence == ("A", "B", "B", "A", "B")
    assert base.primitive_set("L") == ("A", "B")


def test_kb_expand_of_a_doubling_lexicon_prints_a_bounded_part(runner, write):
    path = write(doubling())
    result = runner.invoke(cli, ["expand", "X60", str(path), "--limit", "20"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert len(lines) == 23
    assert lines[-3].startswith("… 20 of the tree's 2,305,843,009,213,693,951 nodes shown")
    assert lines[-2] == "sequence: " + " ".join(["X0"] * 20) + (
        " … (1,152,921,504,606,846,976 primitives in all)"
    )
    assert lines[-1] == "primitives: X0"


def test_kb_expand_of_a_20000_deep_chain_prints_kilobytes_not_800_mb(runner, write):
    path = write(chain(20_000))
    result = runner.invoke(cli, ["expand", "C20000", str(path)])
    assert result.exit_code == 0
    assert len(result.output) < 200_000
    assert "[depth 33] C19967" in result.output
    assert "(20,001 primitives in all)" in result.output


def test_kb_expand_json_says_what_it_left_out(runner, write):
    import json

    path = write(doubling())
    data = json.loads(runner.invoke(cli, ["expand", "X60", str(path), "--format", "json",
                                          "--limit", "5", "--depth", "2"]).output)  # fmt: skip
    assert data["size"] == 2**60 and data["truncated"] is True
    assert [node["depth"] for node in data["tree"]] == [0, 1, 2, 2, 1]
    assert len(data["sequence"]) == 5


def test_a_block_scalar_key_with_a_trailing_newline_is_a_clean_diagnostic(write):
    path = write("primitives:\n  ? |\n    GRASP\n  : grasp\nwords:\n  KEEP: GRASP\n")
    report = kb.validate([path])
    codes = [(d.code, d.position.line) for d in report.errors]
    assert ("E011", 2) in codes
    e011 = next(d for d in report.errors if d.code == "E011")
    assert "did you mean 'GRASP'?" in e011.hint


def test_a_fifo_given_as_a_lexicon_is_refused_without_hanging(runner, tmp_path):
    fifo = tmp_path / "lexicon.yaml"
    os.mkfifo(fifo)
    start = time.perf_counter()
    result = runner.invoke(cli, ["validate", str(fifo)])
    assert time.perf_counter() - start < 5
    assert result.exit_code == 1
    assert "E014 cannot read the file" in result.output and "not a regular file" in result.output


def test_a_file_over_the_size_limit_is_one_diagnostic_before_it_is_read(write):
    path = write(doubling())
    report = kb.read([path], max_bytes=1000).report
    assert [d.code for d in report.diagnostics] == ["E014"]
    assert "more than the 1,000 allowed" in report.diagnostics[0].message


def test_deep_nesting_and_alias_bombs_are_diagnostics(write):
    deep = write("words: " + "[" * 100_000 + "]" * 100_000 + "\n", "deep.yaml")
    report = kb.validate([deep])
    assert [d.code for d in report.diagnostics] == ["E001"]
    assert "nesting" in report.diagnostics[0].message
    bomb = write(
        "a: &a [X, X, X, X, X, X, X, X, X]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
        "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\nprimitives: {X: grasp}\n",
        "bomb.yaml",
    )
    codes = {d.code for d in kb.validate([bomb]).errors}
    assert "E017" in codes


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ("primitives: {P: grasp}\nwords:\n" + "".join(f"  W{i}: P\n" for i in range(6)), (3, 3)),
        (
            "primitives: {P: grasp}\nwords: {" + ", ".join(f"W{i}: P" for i in range(6)) + "}",
            (2, 8),
        ),
        ("primitives: {P: grasp}\nwords:\n  W: [" + ", ".join(["P"] * 6) + "]\n", (3, 6)),
        ("primitives: {P: grasp}\nwords:\n  W: " + " and ".join(["P"] * 6) + "\n", (3, 6)),
    ],
    ids=["section", "flow section", "list description", "description"],
)
def test_more_words_than_the_limit_is_one_diagnostic_naming_the_option(runner, write, text, where):
    path = write(text)
    result = runner.invoke(cli, ["validate", str(path), "--max-words", "5"])
    assert result.exit_code == 1
    assert f"{path}:{where[0]}:{where[1]}: E014" in result.output
    assert "more than the 5 words" in result.output and "--max-words N" in result.output
    assert runner.invoke(cli, ["validate", str(path), "--max-words", "6"]).exit_code == 0


def test_a_section_over_the_limit_stops_the_reading_before_the_rest_is_built(write):
    path = write("primitives: {P: grasp}\nwords:\n" + "".join(f"  W{i}: P\n" for i in range(50)))
    parsed = kb.read([path], max_words=10).draft
    assert parsed.words == () and list(parsed.declared) == []
