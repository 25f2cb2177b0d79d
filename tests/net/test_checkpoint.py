"""Checkpoints round-trip exactly; a missing, damaged or foreign one is a clear error."""

import json
import pickle

import pytest
import torch

import kb
import net
from net.checkpoint import check_output_directory


@pytest.fixture(scope="module")
def run(paper):
    return net.train(paper, net.TrainingConfig(iterations=3000), seeds=[2, 5, 6])


@pytest.fixture
def saved(run, tmp_path):
    directory = tmp_path / "checkpoint"
    net.save_checkpoint(run, directory)
    return directory


def test_a_round_trip_gives_the_same_network(run, saved, paper):
    for seed in run.seeds:
        loaded = net.load_checkpoint(saved, paper, seed)
        trained = run.network(seed)
        for name, tensor in trained.state_dict().items():
            assert torch.equal(tensor, loaded.state_dict()[name])
        assert loaded.activate("ACCEPT") == trained.activate("ACCEPT")
        assert (loaded.seed, loaded.lexicon_hash, loaded.config) == (
            seed,
            paper.content_hash,
            run.config,
        )


def test_the_json_holds_units_config_and_per_level_results(run, saved, paper):
    meta = json.loads((saved / "seed-5.json").read_text())
    assert meta["inputs"] == list(paper.names)
    assert meta["outputs"] == [word.name for word in paper.primitives]
    assert meta["lexicon"]["content_hash"] == paper.content_hash
    assert meta["config"]["iterations"] == 3000
    hg2 = meta["levels"][2]
    assert hg2["name"] == "HG2" and set(hg2["retention"]) == {"BG", "HG1", "HG2"}
    assert hg2["final_rmse"] == pytest.approx(float(run.levels[2].final_rmse[1]))
    assert len(hg2["curves"]["BG"]) == len(hg2["iterations"])


def test_loading_never_unpickles(saved, paper, monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("unpickling")

    monkeypatch.setattr(pickle, "load", refuse)
    monkeypatch.setattr(pickle, "loads", refuse)
    monkeypatch.setattr(torch, "load", refuse)
    net.load_checkpoint(saved, paper, 2)


def test_a_directory_of_several_seeds_needs_a_seed(saved, paper):
    with pytest.raises(net.CheckpointError, match=r"holds 3 seeds \(2, 5-6\); choose one"):
        net.load_checkpoint(saved, paper)
    with pytest.raises(net.CheckpointError, match="has no seed 3; it holds 2, 5-6"):
        net.load_checkpoint(saved, paper, 3)


def test_a_single_seed_needs_none(paper, tmp_path):
    run = net.train(paper, net.TrainingConfig(iterations=500), seeds=[9])
    net.save_checkpoint(run, tmp_path)
    assert net.load_checkpoint(tmp_path, paper).seed == 9


def test_a_missing_checkpoint_is_a_clear_error(paper, tmp_path):
    with pytest.raises(net.CheckpointError, match="no such checkpoint directory"):
        net.load_checkpoint(tmp_path / "nowhere", paper)
    with pytest.raises(net.CheckpointError, match="holds no checkpoint"):
        net.load_checkpoint(tmp_path, paper)


def test_another_lexicon_is_refused(saved, four_levels):
    with pytest.raises(net.CheckpointError, match="trained on lexicon 'stramandinoli2011'"):
        net.load_checkpoint(saved, four_levels, 2)


def test_a_lexicon_changed_in_content_is_refused_but_glosses_do_not_matter(saved, paper, tmp_path):
    text = kb.default_lexicon().read_text()
    assert "hold on to the object" in text and "KEEP and PULL" in text
    glossed = kb.loads(text.replace("hold on to the object", "keep it"))
    assert net.load_checkpoint(saved, glossed, 2).seed == 2
    redefined = kb.loads(text.replace("KEEP and PULL", "KEEP and PUSH"))
    with pytest.raises(net.CheckpointError, match="not on this one"):
        net.load_checkpoint(saved, redefined, 2)


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (lambda d: (d / "seed-2.json").write_text("{not json"), "damaged checkpoint: Invalid JSON"),
        (
            lambda d: (d / "seed-2.json").write_text("{}"),
            "damaged checkpoint: format: Field required",
        ),
        (lambda d: (d / "seed-2.safetensors").write_bytes(b"\x00" * 40), "cannot read the weights"),
        (lambda d: (d / "seed-2.safetensors").unlink(), "cannot read the weights"),
        (
            lambda d: (d / "seed-2.safetensors").write_bytes(
                (d / "seed-5.safetensors").read_bytes()
            ),
            "the weights belong to another checkpoint",
        ),
        (
            lambda d: (d / "seed-2.json").write_text((d / "seed-5.json").read_text()),
            "it says seed 5",
        ),
    ],
)
def test_a_damaged_checkpoint_is_a_clear_error(saved, paper, damage, message):
    damage(saved)
    with pytest.raises(net.CheckpointError, match=message):
        net.load_checkpoint(saved, paper, 2)


def test_truncated_weights_are_a_clear_error(saved, paper):
    weights = saved / "seed-2.safetensors"
    weights.write_bytes(weights.read_bytes()[:-100])
    with pytest.raises(net.CheckpointError, match="cannot read the weights"):
        net.load_checkpoint(saved, paper, 2)


def test_an_existing_checkpoint_is_not_overwritten_unless_asked(run, saved, paper):
    with pytest.raises(net.CheckpointError, match=r"already holds a checkpoint \(3 seeds\)"):
        net.save_checkpoint(run, saved)
    with pytest.raises(net.CheckpointError, match="already holds"):
        check_output_directory(saved)
    smaller = net.train(paper, net.TrainingConfig(iterations=500), seeds=[7])
    net.save_checkpoint(smaller, saved, overwrite=True)
    assert sorted(p.name for p in saved.iterdir()) == ["seed-7.json", "seed-7.safetensors"]
