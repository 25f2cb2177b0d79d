"""The lexicon commands as a user types them: output, formats and exit statuses."""

import json

from groundwork.cli import cli


def test_validate_the_shipped_lexicon_is_clean(runner):
    result = runner.invoke(cli, ["validate"])
    assert result.exit_code == 0
    assert result.output == "1 file, 14 words: no problems\n"


def test_validate_prints_gnu_style_then_the_summary(runner, write):
    path = write("primitives:\n  GRASP: grasp\n  STOP: stop\nwords:\n  KEEP: GRAPS and STOP\n")
    result = runner.invoke(cli, ["validate", str(path)])
    assert result.exit_code == 1
    lines = result.output.splitlines()
    assert lines[0] == f"{path}:2:3: W102 primitive GRASP is used by no word"
    assert f"{path}:5:9: E004 undefined word 'GRAPS' in description of KEEP" in lines
    assert "    hint: did you mean 'GRASP'?" in lines
    assert lines[-1] == "1 file, 3 words: 1 error, 1 warning (E004 x1, W102 x1)"


def test_validate_no_such_path_is_a_usage_error(runner, tmp_path):
    result = runner.invoke(cli, ["validate", str(tmp_path / "nope.yaml")])
    assert result.exit_code == 2
    assert "no such file or directory" in result.output


def test_validate_no_motors_accepts_missing_motor_programs(runner, write):
    path = write("primitives:\n  GRASP: ~\nwords:\n  HOLD: GRASP\n")
    assert runner.invoke(cli, ["validate", str(path)]).exit_code == 1
    assert runner.invoke(cli, ["validate", "--no-motors", str(path)]).exit_code == 0


def test_validate_codes_lists_every_code(runner):
    result = runner.invoke(cli, ["validate", "--codes"])
    assert result.exit_code == 0
    assert "E004  a description names a word that is not defined" in result.output.splitlines()


def test_levels_text_and_json(runner):
    text = runner.invoke(cli, ["levels"])
    assert text.exit_code == 0
    assert text.output.splitlines() == [
        "BG   PUSH PULL GRASP RELEASE STOP SMILE FROWN NEUTRAL",
        "HG1  GIVE RECEIVE KEEP",
        "HG2  ACCEPT REJECT PICK",
    ]
    data = json.loads(runner.invoke(cli, ["levels", "--format", "json"]).output)
    assert [(lv["name"], len(lv["words"])) for lv in data["levels"]] == [
        ("BG", 8),
        ("HG1", 3),
        ("HG2", 3),
    ]


def test_expand_text_and_json(runner):
    text = runner.invoke(cli, ["expand", "ACCEPT"])
    assert text.exit_code == 0
    assert text.output.splitlines() == [
        "ACCEPT",
        "  KEEP",
        "    GRASP",
        "    STOP",
        "  SMILE",
        "  STOP",
        "sequence: GRASP STOP SMILE STOP",
    ]
    data = json.loads(runner.invoke(cli, ["expand", "ACCEPT", "--format", "json"]).output)
    assert data["sequence"] == ["GRASP", "STOP", "SMILE", "STOP"]
    assert data["level"] == 2


def test_expand_unknown_word_is_a_usage_error_with_a_suggestion(runner):
    result = runner.invoke(cli, ["expand", "ACEPT"])
    assert result.exit_code == 2
    assert "kb: error: unknown word 'ACEPT'; did you mean 'ACCEPT'?" in result.output


def test_a_command_on_a_broken_lexicon_lists_its_errors(runner, write):
    path = write("primitives:\n  GRASP: grasp\nwords:\n  KEEP: GRAPS\n  HOLD: KEEP and STPO\n")
    result = runner.invoke(cli, ["levels", str(path)])
    assert result.exit_code == 1
    assert "E004 undefined word 'GRAPS'" in result.output
    assert "E004 undefined word 'STPO'" in result.output
    assert "Traceback" not in result.output


def test_graph_dot_ranks_each_level(runner):
    dot = runner.invoke(cli, ["graph"]).output
    assert 'subgraph "level_HG2" { rank=same; "ACCEPT"; "REJECT"; "PICK"; }' in dot
    assert '"KEEP" -> "ACCEPT";' in dot
    mermaid = runner.invoke(cli, ["graph", "--format", "mermaid"]).output
    assert mermaid.startswith("flowchart BT\n")
    assert "  KEEP --> ACCEPT" in mermaid.splitlines()


def test_every_listed_command_resolves_and_has_help(runner):
    from groundwork.cli import COMMANDS

    listing = runner.invoke(cli, ["--help"]).output
    for name, (_, summary, _) in COMMANDS.items():
        assert f"{name}" in listing and summary in listing
        result = runner.invoke(cli, [name, "--help"])
        assert result.exit_code == 0, (name, result.output)
        assert result.output.startswith(f"Usage: cli {name}")


def _run_and_list_imported(commands: list[list[str]], modules: tuple[str, ...]) -> list[str]:
    """What running ``commands`` in one fresh interpreter prints, then which of ``modules``
    it imported (the last line)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from groundwork.cli import cli\n"
        f"for args in {commands!r}:\n"
        "    try:\n"
        "        cli.main(args, standalone_mode=False)\n"
        "    except SystemExit:\n"
        "        pass\n"
        f"print(sorted(m for m in {modules!r} if m in sys.modules))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    return result.stdout.strip().splitlines()


def test_help_and_validate_import_neither_torch_nor_pybullet():
    printed = _run_and_list_imported(
        [["--help"], ["validate"], ["levels"]], ("torch", "pybullet", "numba", "scipy")
    )
    assert printed[-1] == "[]"


def test_validating_a_clean_lexicon_imports_no_suggestion_or_graph_library():
    """A clean lexicon needs no did-you-mean and no graph: validate stays its 0.2 s process."""
    printed = _run_and_list_imported([["validate"]], ("numpy", "rapidfuzz", "networkx"))
    assert printed == ["1 file, 14 words: no problems", "[]"]


def test_every_cli_hint_names_an_error_class_that_exists():
    import importlib

    from groundwork.cli.common import CLI_HINTS
    from groundwork.errors import GroundworkError

    for target in CLI_HINTS:
        module, name = target.split(":")
        assert issubclass(getattr(importlib.import_module(module), name), GroundworkError)
