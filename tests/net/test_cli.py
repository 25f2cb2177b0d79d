"""kb train, kb activate and kb replicate as a user types them."""

import json

import pytest

from groundwork.cli import cli

QUICK = ["--iterations", "3000", "--quiet"]


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A checkpoint of two seeds of the paper's lexicon, written by kb train."""
    from click.testing import CliRunner

    out = tmp_path_factory.mktemp("train") / "run"
    args = ["train", "--seeds", "2", "--out", str(out), "--figures", *QUICK]
    result = CliRunner().invoke(cli, args)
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
        "manifest.json",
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
    assert result.exit_code == 2
    assert f"training run {out} exists already" in result.output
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


def test_train_with_a_bad_config_is_an_error_that_says_where(runner, tmp_path):
    config = tmp_path / "config.yaml"
    config.write_text("hiden: 8\n")
    result = runner.invoke(cli, ["train", "--config", str(config), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert f"{config}:1:1: unknown key 'hiden'" in result.output
    assert "did you mean 'hidden'?" in result.output
    assert "Traceback" not in result.output


def test_activate_shows_activations_beside_the_expansion(runner, trained):
    out, _ = trained
    result = runner.invoke(
        cli, ["activate", "ACCEPT", "--checkpoint", str(out), "--network-seed", "1"]
    )
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == "ACCEPT (HG2), mlp network, seed 1"
    assert len([line for line in lines if line.startswith("  ")]) == 8
    assert "expansion: GRASP STOP SMILE STOP" in lines


def test_activate_json(runner, trained):
    out, _ = trained
    args = ["activate", "PICK", "--checkpoint", str(out), "--network-seed", "0", "--format", "json"]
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
    assert data["active"] == active == data["generated"]  # the 2011 network: in output order
    assert data["sequence"] == ["GRASP", "STOP", "PULL"]
    assert data["grounded_exactly"] == (set(active) == set(data["expansion"]))
    assert data["sequence_exact"] == (active == data["sequence"])


@pytest.mark.parametrize(
    ("args", "message", "status"),
    [
        (["ACCETP"], "unknown word 'ACCETP'; did you mean 'ACCEPT'?", 2),
        (["ACCEPT"], "holds 2 seeds (0-1); choose one of them\nkb: hint: pass --network-seed", 2),
        (["ACCEPT", "--network-seed", "7"], "has no seed 7", 2),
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
        cli, ["activate", "KEEP", str(lexicon), "--checkpoint", str(out), "--network-seed", "0"]
    )
    assert result.exit_code == 1
    assert "trained on lexicon 'stramandinoli2011'" in result.output


def test_replicate_prints_table_i_beside_the_paper_and_writes_the_figures(runner, tmp_path):
    out = tmp_path / "replication"
    result = runner.invoke(cli, ["replicate", "--seeds", "2", "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    header = (
        "| stage | iterations | learning rate | momentum | paper RMSE | seeds below the paper's "
        "RMSE | ours: median of 2 seeds |"
    )
    assert f"{header} IQR | stuck seeds [95% CI] | mean ± sd |" in lines
    assert any(line.startswith("| BG | 30000 | 0.2 | 0.9 | 0.005840 | 100.0% | 0.00")
               for line in lines)  # fmt: skip
    assert any(line.startswith("| HG2 | 30000 | 0.2 | 0.9 | 0.005042 | ") for line in lines)
    assert any(line.startswith("## Retention (earlier words re-presented,") for line in lines)
    assert not any("published" in line for line in lines)
    for name in ["fig3-BG.png", "fig5-HG1.png", "fig6-HG2.png", "retention.png", "replication.md"]:
        assert (out / name).is_file(), name
    data = json.loads((out / "replication.json").read_text())
    assert data["no-rehearsal"]["config"]["rehearse"] is False
    assert data["rehearsal"]["config"]["rehearse"] is True
    assert (out / "rehearsal" / "seed-1.safetensors").is_file()
    checkpoint = out / "rehearsal"
    activated = runner.invoke(
        cli, ["activate", "ACCEPT", "--checkpoint", str(checkpoint), "--network-seed", "1"]
    )
    assert activated.exit_code == 0, activated.output

    # The README's main job runs kb replicate again in the same clone: the same replication
    # is kept (nothing trained or written), and says so.
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*")}
    again = runner.invoke(cli, ["replicate", "--seeds", "2", "--out", str(out), "-q"])
    assert again.exit_code == 0, again.output
    assert again.output.splitlines()[:-1] == result.output.splitlines()[:-1]
    assert f"kept {out}: it holds this replication already" in again.output
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*")} == before

    # Other settings are another replication: refused unless --force, which replaces it whole.
    other = runner.invoke(cli, ["replicate", "--seeds", "1", "--out", str(out), "-q"])
    assert other.exit_code == 2
    assert "exists already" in other.output and "--force" in other.output
    forced = runner.invoke(cli, ["replicate", "--seeds", "1", "--out", str(out), "-q", "--force"])
    assert forced.exit_code == 0, forced.output
    assert not (out / "rehearsal" / "seed-1.safetensors").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["replication"]


def test_the_default_output_comes_from_the_command_never_from_the_file(
    runner, tmp_path, monkeypatch
):
    lexicon = tmp_path / "work" / "hostile.yaml"
    lexicon.parent.mkdir()
    words = "primitives: {GRASP: grasp, STOP: stop}\nwords: {KEEP: GRASP and STOP}\n"
    lexicon.write_text("name: ../../victim\n" + words)
    monkeypatch.chdir(lexicon.parent)
    result = runner.invoke(cli, ["train", str(lexicon), "--iterations", "200", "-q"])
    assert result.exit_code == 0, result.output
    assert (lexicon.parent / "runs" / "train-victim" / "manifest.json").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["work"]


def test_an_interrupted_training_run_is_refused_by_its_readers(runner, trained, tmp_path):
    import shutil

    out, _ = trained
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    (copy / "manifest.json").unlink()
    result = runner.invoke(
        cli, ["activate", "ACCEPT", "--checkpoint", str(copy), "--network-seed", "0"]
    )
    assert result.exit_code == 1
    assert f"kb: error: {copy}: is an incomplete checkpoint" in result.output
    assert "Traceback" not in result.output


def test_a_second_writer_is_refused_at_start_not_after_training(runner, tmp_path):
    import os
    import time

    from groundwork.lock import exclusive

    out = tmp_path / "run"
    started = time.perf_counter()
    with exclusive(tmp_path / ".run.lock", out):  # a live writer holds the lock
        result = runner.invoke(cli, ["train", "--out", str(out), "--force", "-q"])
    assert result.exit_code == 1
    assert f"another process (pid {os.getpid()}) is writing it" in result.output
    assert time.perf_counter() - started < 20  # 30,000 iterations a level were not trained
    assert not out.exists()


def test_an_infinite_learning_rate_is_refused_before_training(runner, tmp_path):
    result = runner.invoke(cli, ["train", "--learning-rate", "inf", "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "Invalid value for '--learning-rate': inf is not in the range 0<x<=100." in result.output
    assert not (tmp_path / "o").exists()


def test_train_on_a_users_lexicon_prints_no_column_of_the_papers(
    runner, tmp_path, four_levels_file
):
    out = tmp_path / "run"
    args = ["train", str(four_levels_file), "--out", str(out), *QUICK]
    result = runner.invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert result.output.startswith("# four-levels: 1 seed, ")
    assert "paper" not in result.output.lower() and "Table I" not in result.output
    assert "## Exact sequence" in result.output and "## By length of expansion" in result.output
    assert "wrote 1 checkpoint, summary.json to" in result.output
    assert not list(out.glob("*.png"))  # figures only when asked for


def test_the_recurrent_network_is_trained_activated_and_produces_give_in_order(runner, tmp_path):
    out = tmp_path / "recurrent"
    args = ["train", "--model", "recurrent", "--out", str(out), "-q"]
    result = runner.invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert result.output.startswith("# stramandinoli2011: 1 seed, recurrent network, ")
    assert "## Exact sequence" in result.output
    activated = runner.invoke(cli, ["activate", "GIVE", "--checkpoint", str(out)])
    assert activated.exit_code == 0, activated.output
    lines = activated.output.splitlines()
    assert lines[0] == "GIVE (HG1), recurrent network, seed 0"
    steps = [line for line in lines if line.startswith("step ")]
    assert steps == ["step 1: GRASP", "step 2: PUSH", "step 3: RELEASE", "step 4: END"]
    assert "generated: GRASP PUSH RELEASE" in lines
    args = ["activate", "ACCEPT", "--checkpoint", str(out), "--format", "json"]
    data = json.loads(runner.invoke(cli, args).output)
    assert data["architecture"] == "recurrent"
    assert data["sequence"] == ["GRASP", "STOP", "SMILE", "STOP"]  # the expansion's, repeats
    assert data["generated"] == [max(step, key=step.get) for step in data["steps"]][:-1]
    assert data["sequence_exact"] == (data["generated"] == data["sequence"])
    ran = runner.invoke(cli, ["run", "GIVE", "--checkpoint", str(out), "--format", "json"])
    assert ran.exit_code == 0, ran.output
    episode = json.loads(ran.output)
    assert episode["plan"] == ["GRASP", "PUSH", "RELEASE"]  # the robot grasps before it pushes


@pytest.mark.slow
def test_replicate_puts_the_recurrent_network_beside_the_2011_one(runner, tmp_path):
    out = tmp_path / "replication"
    args = ["replicate", "--model", "recurrent", "--seeds", "2", "--out", str(out), "-q"]
    result = runner.invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert "## Each architecture at the end of the curriculum" in result.output
    table = result.output.split("## Each architecture at the end of the curriculum")[1]
    rows = [line for line in table.splitlines() if line.startswith("| HG2 | ")]
    assert [row.split(" | ")[1] for row in rows] == [
        "no-rehearsal",
        "rehearsal",
        "recurrent",
        "recurrent-no-rehearsal",
        "mlp-matched",
    ]
    # Primitives and higher words apart, sets and sequences apart, each setup's capacity named.
    words = result.output.split("## Primitives and higher words apart")[1].splitlines()
    header = next(line for line in words if line.startswith("| setup |")).split(" | ")
    assert header[5:] == ["primitives: exact set", "primitives: exact sequence",
                          "higher words: exact set", "higher words: exact sequence",
                          "all words: exact set", "all words: exact sequence |"]  # fmt: skip
    matched = next(line for line in words if line.startswith("| mlp-matched |")).split(" | ")
    assert matched[1:5] == ["mlp", "16", "0.1", "yes"]
    data = json.loads((out / "replication.json").read_text())
    assert data["recurrent"]["model"] == "recurrent"
    assert (out / "recurrent" / "seed-1.safetensors").is_file()


def test_kb_train_learns_a_lexicon_by_default_and_says_when_a_word_is_not_grounded(
    runner, tmp_path
):
    # The default reading (rehearsal, 16 hidden units: bench_train_defaults.py) keeps every
    # word of the shipped lexicon on these seeds; the paper's forgets the primitives, and the
    # run's last line says so, with what to try.
    out = tmp_path / "default"
    result = runner.invoke(cli, ["train", "--seeds", "2", "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[-1].startswith("wrote 2 checkpoints")
    config = json.loads((out / "summary.json").read_text())["config"]
    assert (config["rehearse"], config["hidden"]) == (True, 16)
    paper = ["train", "--seeds", "2", "--no-rehearse", "--hidden", "8", "-q",
             "--out", str(tmp_path / "paper")]  # fmt: skip
    result = runner.invoke(cli, paper)
    assert result.exit_code == 0, result.output
    last = result.output.splitlines()[-1]
    assert last.startswith("warning: fidelity below 1: not every word ends as its expansion's")
    assert "BG 0.00" in last and "try --rehearse" in last and "--hidden 16 (now 8)" in last
