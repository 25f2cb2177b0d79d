"""kb train, kb activate and kb replicate as a user types them."""

import json

import pytest

from kb.cli import cli

QUICK = ["--iterations", "3000", "--quiet"]


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A checkpoint of two seeds of the paper's lexicon, written by kb train."""
    from click.testing import CliRunner

    out = tmp_path_factory.mktemp("train") / "run"
    result = CliRunner().invoke(cli, ["train", "--seeds", "2", "--out", str(out), *QUICK])
    assert result.exit_code == 0, result.output
    return out, result.output


def test_train_prints_the_table_and_writes_checkpoints_summary_and_figures(trained):
    out, output = trained
    lines = output.splitlines()
    assert any(line.startswith("| BG | 3000 | 0.2 | 0.9 | 0.005840 | 0.0") for line in lines)
    assert any(line.startswith("| HG2 | 3000 | 0.2 | 0.9 | 0.005042 | ") for line in lines)
    for heading in ["## Table I", "## The paper's claim", "## Retention", "## Fidelity"]:
        assert any(line.startswith(heading) for line in lines), heading
    names = sorted(path.name for path in out.iterdir())
    assert names == [
        "retention.png",
        "rmse-BG.png",
        "rmse-HG1.png",
        "rmse-HG2.png",
        "seed-0.json",
        "seed-0.safetensors",
        "seed-1.json",
        "seed-1.safetensors",
        "summary.json",
    ]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["seeds"] == [0, 1] and summary["config"]["iterations"] == 3000
    assert [level["name"] for level in summary["levels"]] == ["BG", "HG1", "HG2"]
    assert (out / "rmse-BG.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_train_refuses_to_overwrite_a_checkpoint_without_force(runner, trained):
    out, _ = trained
    result = runner.invoke(cli, ["train", "--out", str(out), *QUICK])
    assert result.exit_code == 1
    assert "already holds a checkpoint (2 seeds)" in result.output
    assert "--force" in result.output


def test_train_json_a_config_file_and_options(runner, tmp_path, four_levels_file):
    config = tmp_path / "config.yaml"
    config.write_text("iterations: 1000\nhidden: 6\nrecord_every: 250\n")
    args = ["train", str(four_levels_file), "--config", str(config), "--hidden", "5", "--rehearse"]
    result = runner.invoke(cli, [*args, "--out", str(tmp_path / "run"), "--format", "json", "-q"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["config"]["hidden"] == 5 and summary["config"]["rehearse"] is True
    assert summary["config"]["iterations"] == 1000
    assert [level["name"] for level in summary["levels"]] == ["BG", "HG1", "HG2", "HG3"]
    assert summary["levels"][0]["below_claim_at_claim_iteration"] is None  # no iteration 5,000
    assert summary["levels"][0]["paper_rmse"] is None  # not the paper's lexicon


def test_train_with_a_bad_config_is_a_usage_error_that_says_where(runner, tmp_path):
    config = tmp_path / "config.yaml"
    config.write_text("hiden: 8\n")
    result = runner.invoke(cli, ["train", "--config", str(config), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert f"{config}:1: unknown key 'hiden'; did you mean 'hidden'?" in result.output
    assert "Traceback" not in result.output


def test_activate_shows_activations_beside_the_expansion(runner, trained):
    out, _ = trained
    result = runner.invoke(cli, ["activate", "ACCEPT", "--checkpoint", str(out), "--seed", "1"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == "ACCEPT (HG2), seed 1"
    assert len([line for line in lines if line.startswith("  ")]) == 8
    assert "expansion: GRASP STOP SMILE" in lines


def test_activate_json(runner, trained):
    out, _ = trained
    args = ["activate", "PICK", "--checkpoint", str(out), "--seed", "0", "--format", "json"]
    data = json.loads(runner.invoke(cli, args).output)
    assert data["expansion"] == ["GRASP", "STOP", "PULL"]
    assert list(data["activations"]) == [
        "PUSH",
        "PULL",
        "GRASP",
        "RELEASE",
        "STOP",
        "SMILE",
        "FROWN",
        "NEUTRAL",
    ]
    active = [name for name, value in data["activations"].items() if value > data["threshold"]]
    assert data["active"] == active
    assert data["grounded_exactly"] == (set(active) == set(data["expansion"]))


@pytest.mark.parametrize(
    ("args", "message", "status"),
    [
        (["ACCETP"], "unknown word 'ACCETP'; did you mean 'ACCEPT'?", 2),
        (["ACCEPT"], "holds 2 seeds (0-1); choose one (--seed; for kb run, --network-seed)", 1),
        (["ACCEPT", "--seed", "7"], "has no seed 7", 1),
    ],
)
def test_activate_errors_are_clean(runner, trained, args, message, status):
    out, _ = trained
    result = runner.invoke(cli, ["activate", *args, "--checkpoint", str(out)])
    assert result.exit_code == status
    assert message in result.output
    assert "Traceback" not in result.output


def test_activate_with_another_lexicon_is_refused(runner, trained, tmp_path):
    out, _ = trained
    lexicon = tmp_path / "other.yaml"
    lexicon.write_text("primitives: {GRASP: grasp, STOP: stop}\nwords: {KEEP: GRASP and STOP}\n")
    result = runner.invoke(
        cli, ["activate", "KEEP", str(lexicon), "--checkpoint", str(out), "--seed", "0"]
    )
    assert result.exit_code == 1
    assert "trained on lexicon 'stramandinoli2011'" in result.output


def test_replicate_prints_table_i_beside_the_paper_and_writes_the_figures(runner, tmp_path):
    out = tmp_path / "replication"
    result = runner.invoke(cli, ["replicate", "--seeds", "2", "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    header = "| stage | iterations | learning rate | momentum | paper RMSE | ours: mean ± sd over 2 seeds |"  # noqa: E501
    assert f"{header} ours: median |" in lines
    assert any(line.startswith("| BG | 30000 | 0.2 | 0.9 | 0.005840 | 0.00") for line in lines)
    assert any(line.startswith("| HG2 | 30000 | 0.2 | 0.9 | 0.005042 | ") for line in lines)
    assert any(line.startswith("## Retention (with rehearsal)") for line in lines)
    for name in ["fig3-BG.png", "fig5-HG1.png", "fig6-HG2.png", "retention.png", "replication.md"]:
        assert (out / name).is_file(), name
    data = json.loads((out / "replication.json").read_text())
    assert data["published"]["config"]["rehearse"] is False
    assert data["rehearsal"]["config"]["rehearse"] is True
    assert (out / "rehearsal" / "seed-1.safetensors").is_file()
