"""Editor and CI integration of the lexicon commands: standard input, SARIF, GitHub
annotations, node-link JSON, the starter lexicon, and lexicons whose motors are still to come."""

import json
from pathlib import Path

import jsonschema
import networkx as nx
import yaml

import kb
from groundwork.cli import cli

SARIF_SCHEMA = Path(__file__).parents[1] / "data" / "sarif-schema-2.1.0.json"
BROKEN = "primitives:\n  GRASP: grasp\n  GRASP: grasp\nwords:\n  KEEP: GRAPS and GRASP\n"


def test_validate_reads_standard_input(runner):
    result = runner.invoke(cli, ["validate", "-"], input=BROKEN)
    assert result.exit_code == 1
    assert "<stdin>:5:9: E004 undefined word 'GRAPS' in description of KEEP" in result.output
    clean = runner.invoke(cli, ["validate", "-"], input="primitives: {GRASP: grasp}\n")
    assert clean.exit_code == 0
    assert clean.output == "1 file, 1 word: no problems\n"


def test_the_same_file_given_twice_is_read_once(runner, write):
    path = write(BROKEN, "dir/a.yaml")
    result = runner.invoke(cli, ["validate", str(path.parent), str(path.parent), str(path)])
    assert result.output.count("E004 undefined word") == 1
    assert result.output.splitlines()[-1].startswith("1 file, ")


def test_sarif_is_valid_against_the_official_schema(runner, write):
    path = write(BROKEN)
    result = runner.invoke(cli, ["validate", "--format", "sarif", str(path)])
    assert result.exit_code == 1
    sarif = json.loads(result.output)
    schema = json.loads(SARIF_SCHEMA.read_text(encoding="utf-8"))
    jsonschema.Draft4Validator(schema, format_checker=jsonschema.FormatChecker()).validate(sarif)
    results = sarif["runs"][0]["results"]
    assert {(r["ruleId"], r["level"]) for r in results} == {("E005", "error"), ("E004", "error")}
    e005 = next(r for r in results if r["ruleId"] == "E005")
    region = e005["locations"][0]["physicalLocation"]["region"]
    assert (region["startLine"], region["startColumn"]) == (3, 3)
    assert e005["relatedLocations"][0]["message"]["text"] == "GRASP first defined here"
    rules = sarif["runs"][0]["tool"]["driver"]["rules"]
    assert rules[e005["ruleIndex"]]["id"] == "E005"


def test_a_clean_lexicon_is_a_sarif_run_without_results(runner):
    sarif = json.loads(runner.invoke(cli, ["validate", "--format", "sarif"]).output)
    jsonschema.Draft4Validator(json.loads(SARIF_SCHEMA.read_text())).validate(sarif)
    assert sarif["runs"][0]["results"] == []


def test_github_format_prints_one_annotation_per_diagnostic(runner, write):
    path = write(BROKEN)
    result = runner.invoke(cli, ["validate", "--format", "github", str(path)])
    assert result.exit_code == 1
    annotations = [line for line in result.output.splitlines() if line.startswith("::")]
    assert annotations[0].startswith(f"::error file={path},line=3,col=3,title=E005::")
    assert annotations[1] == (
        f"::error file={path},line=5,col=9,title=E004::undefined word 'GRAPS' in description "
        "of KEEP%0Ahint: did you mean 'GRASP'?"
    )


def test_graph_json_is_node_link_data_networkx_reads_back(runner):
    data = json.loads(runner.invoke(cli, ["graph", "--format", "json"]).output)
    graph = nx.node_link_graph(data, edges="links")
    base = kb.load()
    assert list(graph.nodes) == list(base.names)
    assert set(graph.edges) == set(base.graph.edges)
    assert graph.nodes["ACCEPT"] == {"kind": "defined", "level": 2, "motor": None}
    assert graph.nodes["GRASP"]["motor"] == "grasp"


def test_init_writes_a_starter_that_validates_and_refuses_to_overwrite(runner, tmp_path):
    target = tmp_path / "new"
    result = runner.invoke(cli, ["init", str(target)])
    assert result.exit_code == 0, result.output
    starter = target / "lexicon.yaml"
    text = starter.read_text(encoding="utf-8")
    assert text.count("\n#") >= 10, "the starter explains the format in comments"
    assert runner.invoke(cli, ["validate", "--strict", str(starter)]).exit_code == 0
    assert [len(level.words) for level in kb.load([starter]).levels] == [6, 2, 1]
    starter.write_text("# mine\n", encoding="utf-8")
    again = runner.invoke(cli, ["init", str(target)])
    assert again.exit_code == 2
    assert "exists already" in again.output and "--force" in again.output
    assert starter.read_text(encoding="utf-8") == "# mine\n"
    assert runner.invoke(cli, ["init", "--force", str(target)]).exit_code == 0


def test_a_command_without_path_beside_a_starter_says_it_used_the_paper_s_lexicon(
    runner, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    assert runner.invoke(cli, ["init"]).exit_code == 0
    defaulted = runner.invoke(cli, ["levels"])
    assert defaulted.exit_code == 0 and defaulted.stdout.startswith("BG   PUSH PULL GRASP")
    assert defaulted.stderr == (
        "kb: no PATH given, so the paper's lexicon is used; for yours, add lexicon.yaml to the "
        "command (kb levels ... lexicon.yaml)\n"
    )
    given = runner.invoke(cli, ["levels", "lexicon.yaml"])
    assert given.exit_code == 0 and given.stderr == ""
    assert "`kb validate lexicon.yaml`" in Path("lexicon.yaml").read_text(encoding="utf-8")


def test_init_names_a_schema_that_resolves_beside_the_lexicon(runner, tmp_path):
    assert runner.invoke(cli, ["init", str(tmp_path)]).exit_code == 0
    text = (tmp_path / "lexicon.yaml").read_text(encoding="utf-8")
    first = text.splitlines()[0]
    assert first.startswith("# yaml-language-server: $schema=")
    schema = json.loads((tmp_path / first.split("=", 1)[1]).read_text(encoding="utf-8"))
    assert schema["$id"] == "urn:groundwork-transfer:schema:lexicon"
    jsonschema.validate(yaml.safe_load(text), schema)


def test_levels_expand_and_graph_read_what_kb_ground_writes(runner, write):
    path = write(
        "primitives:\n  GRASP: {motor: ~, gloss: g}\n  STOP: ~\nwords:\n  KEEP: GRASP and STOP\n"
    )
    warning = (
        "kb: warning: 2 primitives have no motor program yet (GRASP, STOP); "
        "kb run, evaluate and decide need one for each"
    )
    levels = runner.invoke(cli, ["levels", str(path)])
    assert levels.exit_code == 0
    assert levels.stdout.splitlines() == ["BG   GRASP STOP", "HG1  KEEP"]
    assert levels.stderr.splitlines() == [warning]
    expanded = runner.invoke(cli, ["expand", "KEEP", str(path)])
    assert expanded.stdout.splitlines()[-1] == "sequence: GRASP STOP"
    assert runner.invoke(cli, ["graph", str(path)]).exit_code == 0
    assert runner.invoke(cli, ["analyze", str(path)]).exit_code == 0
    quiet = runner.invoke(cli, ["levels", "--no-motors", str(path)])
    assert (quiet.exit_code, quiet.stderr) == (0, "")
    assert runner.invoke(cli, ["validate", str(path)]).exit_code == 1  # E016: validate is strict
    assert runner.invoke(cli, ["run", "KEEP", str(path)]).exit_code == 1


def test_a_misspelt_section_is_one_error_not_one_per_word(runner, write):
    path = write(
        "primitive:\n  GRASP: grasp\n  STOP: stop\nwords:\n  KEEP: GRASP and STOP\n"
        "  HOLD: KEEP and GRASP\n"
    )
    report = kb.validate([path])
    assert [(d.code, d.position.line) for d in report.diagnostics] == [("E003", 1)]
    assert "did you mean 'primitives'?" in report.diagnostics[0].hint
