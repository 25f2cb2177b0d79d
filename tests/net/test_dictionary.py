"""kb train --model dictionary on a small dictionary: a CSV through kb import table and kb ground,
trained by grounding transfer beside its control; the JSON contract, the checkpoint, resuming."""

import json
import random
from pathlib import Path

import numpy as np
import pytest

import kb
import net
from groundwork.app import scale as app
from groundwork.cli import cli
from groundwork.cli.network import dictionary_text
from net import scale
from net.transfer import transfer_targets

MEASURES = ("precision", "recall", "f1", "exact", "discriminability")


def dictionary_csv(path: Path, words: int = 60, seed: int = 3) -> Path:
    """A made-up dictionary: each word defined by two to four others (cycles and all)."""
    rng = random.Random(seed)
    syllables = ["ka", "lo", "mi", "nu", "pe", "ra", "si", "to", "ve", "zu", "ba", "de"]
    names = sorted({"".join(rng.choice(syllables) for _ in range(3)) for _ in range(4 * words)})
    names = names[:words]
    rows = ["word,definition"]
    rows += [f"{name},{' '.join(rng.sample(names, rng.randint(2, 4)))}" for name in names]
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def grounded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The dictionary grounded by kb ground: primitives without motor programs."""
    from click.testing import CliRunner

    where = tmp_path_factory.mktemp("dictionary")
    runner = CliRunner()
    table = dictionary_csv(where / "dictionary.csv")
    imported = runner.invoke(cli, ["import", "table", "--file", str(table), "--out", str(where)])
    assert imported.exit_code == 0, imported.output
    lexicon = where / "grounded.yaml"
    ground = ["ground", "--dictionary", str(where / "dictionary.yaml"), "--lexicon", str(lexicon)]
    result = runner.invoke(cli, [*ground, "--moves", "20000"])
    assert result.exit_code == 0, result.output
    return lexicon


@pytest.fixture(scope="module")
def trained(grounded: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    from click.testing import CliRunner

    out = tmp_path_factory.mktemp("run") / "run"
    command = ["train", str(grounded), "--model", "dictionary", "--out", str(out), "-q"]
    result = CliRunner().invoke(cli, [*command, "--format", "json"])
    assert result.exit_code == 0, result.output
    return out, json.loads(result.output)


def test_a_grounded_dictionary_trains_without_motor_programs(trained, grounded):
    out, summary = trained
    base = kb.load([grounded], require_motors=False)
    assert [level["name"] for level in summary["levels"]] == [lv.name for lv in base.levels]
    assert {"seed-0.json", "seed-0.safetensors", "summary.json", "depth.png"} <= {
        path.name for path in out.iterdir()
    }


def test_every_level_reports_the_contract_for_transfer_and_control(trained):
    _, summary = trained
    for part in (summary, summary["control"]):
        assert len(part["levels"]) == len(summary["levels"])
        for level in part["levels"]:
            for name in MEASURES:
                assert 0.0 <= level[name] <= 1.0, (level["name"], name)


def test_the_primitives_are_grounded_and_transfer_stays_near_its_control(trained):
    _, summary = trained
    grounding = summary["levels"][0]
    assert grounding["exact"] == 1.0 and grounding["target"]["exact"] == 1.0
    # grounding transfer learns most of each word's primitives, and tells words apart
    assert summary["overall"]["f1"] > 0.85
    assert summary["overall"]["discriminability"] > 0.9
    # the control, taught the symbolic sets themselves, is at least as faithful
    assert summary["control"]["overall"]["f1"] >= summary["overall"]["f1"]


def test_the_checkpoint_activates_a_word(trained, grounded, runner):
    out, _ = trained
    word = kb.load([grounded], require_motors=False).levels[1].words[0]
    result = runner.invoke(
        cli, ["activate", word, str(grounded), "--checkpoint", str(out), "--format", "json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["architecture"] == "dictionary" and data["word"] == word


def test_one_seed_only(grounded, runner, tmp_path):
    command = ["train", str(grounded), "--model", "dictionary", "--seeds", "2"]
    result = runner.invoke(cli, [*command, "--out", str(tmp_path / "out")])
    assert result.exit_code == 2 and "--seeds" in result.output
    assert "Traceback" not in result.output


def test_a_stopped_run_resumes_from_its_last_kept_level_with_the_same_result(
    grounded, tmp_path, monkeypatch
):
    base = kb.load([grounded], require_motors=False)
    config = net.TrainingConfig(model="dictionary", epochs=2, grounding_epochs=10)
    whole = app.train(base, config, 0, tmp_path / "whole").summary
    monkeypatch.setattr(app, "KEEP_SECONDS", 0.0)

    class Stop(Exception):
        pass

    def stop_at_level_4(levels: int) -> None:
        stop_at_level_4.done += levels
        if stop_at_level_4.done == 4:
            raise Stop

    stop_at_level_4.done = 0
    out = tmp_path / "stopped"
    with pytest.raises(Stop):
        app.train(base, config, 0, out, progress=stop_at_level_4)
    assert not out.exists() and app.progress_directory(out).is_dir()
    resumed = app.train(base, config, 0, out)
    assert resumed.resumed_at == 3  # the state after level 3 was the last one kept
    assert not app.progress_directory(out).exists()
    for part in ("levels", "forgetting", "control"):
        assert _without_time(resumed.summary[part]) == _without_time(whole[part])


def test_forgetting_is_measured_as_later_levels_train(grounded, tmp_path):
    """Every ``forgetting_every`` levels and after the last, each level so far is judged
    again: right after a level its point is what that level reported, and the last point is
    what the report calls the end."""
    base = kb.load([grounded], require_motors=False)
    config = net.TrainingConfig(
        model="dictionary", epochs=2, grounding_epochs=10, forgetting_every=2
    )
    summary = app.train(base, config, 0, tmp_path / "run").summary
    n = len(summary["levels"])
    assert n >= 4
    for role in (summary, summary["control"]):
        curve = role["forgetting"]
        assert [point["after"] for point in curve] == sorted({*range(1, n, 2), n - 1})
        for point in curve:
            assert len(point["f1"]) == len(point["exact"]) == point["after"] + 1
            level = role["levels"][point["after"]]
            assert point["name"] == level["name"]
            assert point["f1"][-1] == pytest.approx(level["sampled"]["f1"])
        assert [lv["at_end"]["f1"] for lv in role["levels"]] == curve[-1]["f1"]
    last = summary["forgetting"][-1]
    assert f"| {last['name']} | {last['mean_f1']:.3f} ({last['mean_f1_then']:.3f}) |" in (
        dictionary_text(summary)
    )


def test_the_forgetting_curve_holds_the_outputs_of_a_chunk_of_words_at_a_time(
    monkeypatch, grounded
):
    """A point of the forgetting curve judges every level's sample so far again, but never
    forwards more than ``CHUNK`` of them at once (all at once was 1 GB of outputs at the end of
    the first-senses WordNet), and the point is the same as judged all at once."""
    base = kb.load([grounded], require_motors=False)
    config = net.TrainingConfig(model="dictionary", epochs=2, grounding_epochs=10)
    run = scale.train(base, scale.start(base, config, 0))
    judged_at_once = run.judged.curve[-1]
    assert sum(map(len, run.judged.samples)) > 8
    asked: list[int] = []
    outputs = scale.Learner.outputs

    def spied(learner: scale.Learner, units: np.ndarray):
        asked.append(len(units))
        return outputs(learner, units)

    monkeypatch.setattr(scale, "CHUNK", 4)
    monkeypatch.setattr(scale.Learner, "outputs", spied)
    scale.remeasured(run.transfer, scale.Tables.of(base), run.judged, judged_at_once["name"])
    assert max(asked) <= 4
    assert run.judged.curve[-1] == judged_at_once


def _without_time(data: object) -> object:
    if isinstance(data, dict):
        return {k: _without_time(v) for k, v in data.items() if k != "seconds"}
    if isinstance(data, list):
        return [_without_time(v) for v in data]
    return data


def test_readout_targets_are_the_union_of_what_each_description_word_reads_out():
    base = kb.loads("primitives: {GRASP: grasp, STOP: stop}\nwords: {KEEP: GRASP and STOP}")
    soft = lambda units: np.array([[[0.7, 0.2], [0.4, 0.9]]])[:, units]  # noqa: E731
    assert transfer_targets(base, ["KEEP"], soft, "max").tolist() == [[[0.7, 0.9]]]
    assert transfer_targets(base, ["KEEP"], soft, "readout").tolist() == [[[1.0, 1.0]]]
    assert transfer_targets(base, ["KEEP"], soft, "readout", 0.8).tolist() == [[[0.0, 1.0]]]


def test_the_dictionary_loop_judges_against_the_symbolic_sets_it_never_trains_on(grounded):
    """Transfer's targets come from the network: a network whose primitives read nothing out
    passes on nothing (readout), whatever the symbolic sets say."""
    base = kb.load([grounded], require_motors=False)
    config = net.TrainingConfig(model="dictionary", combine="readout")
    run = scale.start(base, config, 0)
    run.transfer.tensors["output.bias"][:] = -50.0  # every output off
    targets, control = scale.DictionaryLevels(base, run, scale.Tables.of(base)).targets(1)
    assert targets.sum() == 0.0
    assert control.sum() > 0


def test_the_2011_network_refuses_a_dictionary_it_cannot_hold(
    monkeypatch, grounded, runner, tmp_path
):
    import net.mlp

    monkeypatch.setattr(net.mlp, "MAX_HIDDEN_BYTES", 1000)
    result = runner.invoke(cli, ["train", str(grounded), "--out", str(tmp_path / "out"), "-q"])
    assert result.exit_code == 2 and "model 'dictionary'" in result.output
