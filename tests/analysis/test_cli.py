"""``kb analyze`` and ``kb ground`` as a user types them: outputs, files and exit statuses."""

import json

import kb
from groundwork.cli import cli

from .test_dictionary import DICTIONARY


def test_analyze_prints_the_word_level_and_primitive_tables(runner):
    result = runner.invoke(cli, ["analyze"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == "stramandinoli2011: 14 words, 3 levels"
    accept = next(line for line in lines if line.startswith("ACCEPT"))
    assert accept.split() == ["ACCEPT", "HG2", "GRASP", "STOPx2", "SMILE", "4", "6", "3", "0", "0"]
    assert any(line.split()[:3] == ["HG2", "3", "3.67"] for line in lines)
    assert any(line.split() == ["GRASP", "6", "100%"] for line in lines)


def test_analyze_json_has_every_figure(runner):
    data = json.loads(runner.invoke(cli, ["analyze", "--format", "json"]).output)
    assert data["words"] == 14
    keep = next(w for w in data["per_word"] if w["word"] == "KEEP")
    assert keep == {
        "word": "KEEP",
        "level": 1,
        "level_name": "HG1",
        "distinct_primitives": 2,
        "primitives": ["GRASP", "STOP"],
        "multiset": {"GRASP": 1, "STOP": 1},
        "expansion_size": 2,
        "tree_size": 3,
        "fan_in": 2,
        "dependents": 2,
        "transitive_dependents": 2,
    }
    assert [level["words"] for level in data["levels"]] == [8, 3, 3]
    assert data["reach"][0] == {"primitive": "GRASP", "words": 6, "share": 1.0}


def test_analyze_lists_primitives_up_to_the_limit_and_counts_them_all(runner):
    data = json.loads(
        runner.invoke(cli, ["analyze", "--format", "json", "--primitives-limit", "2"]).output
    )
    words = {w["word"]: w for w in data["per_word"]}
    assert words["KEEP"]["primitives"] == ["GRASP", "STOP"]
    assert words["ACCEPT"]["primitives"] is None and words["ACCEPT"]["multiset"] is None
    assert words["ACCEPT"]["distinct_primitives"] == 3
    assert words["ACCEPT"]["expansion_size"] == 4
    text = runner.invoke(cli, ["analyze", "--primitives-limit", "2"]).output
    assert "(3 primitives)" in next(line for line in text.splitlines() if line.startswith("ACCEPT"))


def test_analyze_warns_about_words_the_network_cannot_tell_apart(runner, write):
    path = write(
        "primitives: {GRASP: grasp, STOP: stop}\n"
        "words: {KEEP: [GRASP, STOP], HOLD: [STOP, GRASP]}\n"
    )
    result = runner.invoke(cli, ["analyze", str(path), "--format", "json"])
    assert result.exit_code == 0
    assert "warning: KEEP, HOLD are grounded in the same primitives (GRASP, STOP)" in result.stderr
    assert json.loads(result.stdout)["indistinguishable"] == [["KEEP", "HOLD"]]


def test_analyze_plots_are_written(runner, tmp_path):
    out = tmp_path / "figures"
    result = runner.invoke(cli, ["analyze", "--plots", str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    for name in ("levels", "expansion", "reach"):
        assert (out / f"{name}.png").read_bytes().startswith(b"\x89PNG")


def test_analyze_dictionary_json_contract(runner, write):
    path = write(DICTIONARY)
    result = runner.invoke(cli, ["analyze", "--dictionary", str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["words"] == 9
    for part in ("kernel", "core", "satellites", "grounding_set"):
        assert data[part]["size"] == len(data[part]["words"])
    assert data["core"]["words"] == ["A", "B", "C"]
    assert data["grounding_set"]["size"] == data["grounding_set"]["lower_bound"] == 3
    assert data["lower_bound"] == 3
    assert data["curriculum"][0]["words"] == data["grounding_set"]["words"]


def test_analyze_dictionary_text_and_plots(runner, write, tmp_path):
    path = write(DICTIONARY)
    result = runner.invoke(
        cli, ["analyze", "--dictionary", str(path), "--plots", str(tmp_path / "f")]
    )
    assert result.exit_code == 0, result.output
    rows = [line.split() for line in result.stdout.splitlines()]
    assert ["core", "3", "33.3%", "1", "component"] in rows
    assert ["satellites", "4", "44.4%", "3", "components"] in rows
    assert ["grounding", "set", "3", "33.3%", "proven", "minimum", "(reduction)"] in rows
    for name in ("structure", "components", "curriculum"):
        assert (tmp_path / "f" / f"{name}.png").is_file()


def test_analyze_dictionary_needs_a_path(runner):
    result = runner.invoke(cli, ["analyze", "--dictionary"])
    assert result.exit_code == 2
    assert "needs the PATH of a dictionary" in result.output


def test_analyze_dictionary_with_errors_lists_them(runner, write):
    path = write("words:\n  A: [B]\n  B: [A, CC]\n")
    result = runner.invoke(cli, ["analyze", "--dictionary", str(path)])
    assert result.exit_code == 1
    assert "E004 undefined word 'CC' in description of B" in result.stderr


def test_a_cyclic_lexicon_without_dictionary_is_an_error(runner, write):
    path = write("words:\n  A: [B]\n  B: [A]\n")
    result = runner.invoke(cli, ["analyze", str(path)])
    assert result.exit_code == 1
    assert "E008" in result.stderr


def test_ground_writes_a_lexicon_that_validates_without_motors(runner, write, tmp_path):
    out = tmp_path / "grounded.yaml"
    result = runner.invoke(
        cli, ["ground", "--dictionary", str(write(DICTIONARY)), "--lexicon", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert f"wrote {out}: 3 primitives (the grounding set, minimum) and 6 words" in result.output
    validated = runner.invoke(cli, ["validate", "--no-motors", str(out)])
    assert validated.exit_code == 0, validated.output
    with_motors = runner.invoke(cli, ["validate", str(out)])
    assert with_motors.exit_code == 1
    assert "3 errors, 0 warnings (E016 x3)" in with_motors.output
    base = kb.load([out], require_motors=False)
    assert len(base.primitives) == 3 and len(base) == 9
    assert "P" in {word.name for word in base.primitives}


def test_ground_keeps_definitions_and_glosses(runner, write, tmp_path):
    dictionary = write(
        "words:\n"
        '  HEN: {is: [EGG], gloss: "a bird that lays \\"eggs\\""}\n'
        "  EGG: {is: [HEN], gloss: 'what a hen lays: round'}\n"
        "  NEST: {is: [HEN, EGG]}\n"
    )
    out = tmp_path / "grounded.yaml"
    assert (
        runner.invoke(
            cli, ["ground", "--dictionary", str(dictionary), "--lexicon", str(out)]
        ).exit_code
        == 0
    )
    base = kb.load([out], require_motors=False)
    original = {w.name: w for w in kb.load_dictionary([dictionary])[0].words}
    for word in base.words:
        assert word.gloss == original[word.name].gloss
        if not word.is_primitive:
            assert word.description == original[word.name].description
    assert base.levels[0].words in (("HEN",), ("EGG",))


def test_ground_keeps_the_motor_programs_a_dictionary_gives(runner, tmp_path):
    out = tmp_path / "grounded.yaml"
    paper = str(kb.default_lexicon())
    assert (
        runner.invoke(cli, ["ground", "--dictionary", paper, "--lexicon", str(out)]).exit_code == 0
    )
    assert runner.invoke(cli, ["validate", str(out)]).exit_code == 0
    grounded, shipped = kb.load([out]), kb.load()
    assert {w.name: w.motor for w in grounded.primitives} == {
        w.name: w.motor for w in shipped.primitives
    }
    assert [lv.words for lv in grounded.levels] == [lv.words for lv in shipped.levels]


def test_an_unwritable_output_is_a_clean_error(runner, write, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    path = str(write(DICTIONARY))
    result = runner.invoke(
        cli, ["ground", "--dictionary", path, "--lexicon", str(blocker / "x.yaml")]
    )
    assert result.exit_code == 1
    assert "Traceback" not in result.output and "x.yaml" in result.output
    result = runner.invoke(cli, ["analyze", "--plots", str(blocker / "plots"), "-q"])
    assert result.exit_code == 1
    assert "Traceback" not in result.output


def test_analyze_prints_at_most_twenty_indistinguishable_groups(runner, write):
    lines = ["primitives:"] + [f"  P{i}: push" for i in range(25)] + ["words:"]
    lines += [f"  A{i}: P{i}" for i in range(25)]
    path = write("\n".join(lines) + "\n")
    result = runner.invoke(cli, ["analyze", str(path)])
    warnings = [line for line in result.stderr.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 21
    assert "... and 5 more groups" in warnings[-1]
    data = json.loads(runner.invoke(cli, ["analyze", str(path), "--format", "json"]).stdout)
    assert len(data["warnings"]) == 25


def test_linear_rounds_alone_give_a_bound_the_rules_do_not(runner, tmp_path):
    # A circle of 150 words, each defining the next three: no reduction rule applies, so without
    # programs the bound is 0; the linear relaxation over the cycles gives one (at most the set).
    size = 150
    rows = "".join(" ".join(str((i + s) % size + 1) for s in (1, 2, 3)) + "\n" for i in range(size))
    path = tmp_path / "circle.gr"
    path.write_text(f"{size} {3 * size} 0\n{rows}", encoding="utf-8")

    def grounding(*options: str) -> dict:
        result = runner.invoke(cli, ["analyze", "--dictionary", str(path), "--format", "json",
                                     "--quiet", "--rounds", "0", *options])  # fmt: skip
        assert result.exit_code == 0, result.output
        return json.loads(result.stdout)["grounding_set"]

    without = grounding()
    assert without["lower_bound"] == 0 and without["bounds"] == []
    linear = grounding("--linear-rounds", "20")
    assert linear["budget"]["linear_rounds"] == 20 and linear["rounds"] == 0
    assert linear["reduced_components"] == 1 and linear["components_solved_exactly"] == 0
    assert 0 < linear["bounds"][0] <= linear["lower_bound"] <= linear["size"]
    assert linear["bounds"] == sorted(linear["bounds"])  # each round's bound is kept or raised
    assert linear["words"] == without["words"]  # the bound's programs leave the set alone
