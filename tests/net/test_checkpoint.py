"""Checkpoints round-trip exactly; a missing, damaged or foreign one is a clear error."""

import dataclasses
import hashlib
import json
import pickle
import struct

import pytest
import torch

import kb
import net
from groundwork.errors import InputError, OutputExistsError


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
        (lambda d: (d / "seed-2.safetensors").write_bytes(b"\x00" * 40), "SHA-256 differs"),
        (
            lambda d: (d / "seed-2.safetensors").write_bytes(
                (d / "seed-5.safetensors").read_bytes()
            ),
            "SHA-256 differs",
        ),
        (
            lambda d: (d / "seed-2.json").write_text((d / "seed-5.json").read_text()),
            "it says seed 5",
        ),
    ],
)
def test_a_damaged_checkpoint_is_a_clear_error(saved, paper, damage, message):
    damage(saved)
    _reseal(saved)  # as if crafted: the manifest agrees with the damage
    with pytest.raises(net.CheckpointError, match=message):
        net.load_checkpoint(saved, paper, 2)


def test_truncated_weights_are_a_clear_error(saved, paper):
    weights = saved / "seed-2.safetensors"
    weights.write_bytes(weights.read_bytes()[:-100])
    with pytest.raises(net.CheckpointError, match="SHA-256 differs"):
        net.load_checkpoint(saved, paper, 2)


def test_an_existing_checkpoint_is_not_overwritten_unless_asked(run, saved, paper):
    with pytest.raises(OutputExistsError, match="exists already"):
        net.save_checkpoint(run, saved)
    smaller = net.train(paper, net.TrainingConfig(iterations=500), seeds=[7])
    net.save_checkpoint(smaller, saved, overwrite=True)
    assert sorted(p.name for p in saved.iterdir()) == [
        "manifest.json",
        "seed-7.json",
        "seed-7.safetensors",
    ]


def test_a_changed_json_or_a_missing_file_is_found_by_the_manifest(saved, paper):
    meta = saved / "seed-2.json"
    meta.write_text(meta.read_text().replace('"seed": 2', '"seed":  2'))
    with pytest.raises(InputError, match=r"seed-2\.json: does not match the checkpoint's manifest"):
        net.load_checkpoint(saved, paper, 2)
    (saved / "seed-5.safetensors").unlink()
    with pytest.raises(InputError, match=r"incomplete checkpoint: seed-5\.safetensors is missing"):
        net.load_checkpoint(saved, paper, 6)


def test_an_interrupted_checkpoint_is_refused(saved, paper):
    (saved / "manifest.json").unlink()
    with pytest.raises(InputError, match=r"is an incomplete checkpoint: it has no manifest\.json"):
        net.load_checkpoint(saved, paper, 2)


def _reseal(directory):
    """Make the manifest agree with the files as they are now (what a crafter would do)."""
    names = sorted(p.name for p in directory.iterdir() if p.name != "manifest.json")
    hashes = {name: hashlib.sha256((directory / name).read_bytes()).hexdigest() for name in names}
    (directory / "manifest.json").write_text(json.dumps({"kind": "checkpoint", "files": hashes}))


def _rewrite_weights(directory, seed, change):
    """Rewrite seed's weights with ``change(tensors)`` applied, and make the JSON agree with
    the new file (its SHA-256), as a crafted checkpoint would."""
    from safetensors.torch import load, save

    weights = directory / f"seed-{seed}.safetensors"
    data = weights.read_bytes()
    from safetensors import safe_open

    with safe_open(weights, framework="pt") as handle:
        tag = handle.metadata()
    tensors = change(load(data))
    new = save(tensors, metadata=tag)
    weights.write_bytes(new)
    meta_path = directory / f"seed-{seed}.json"
    meta = json.loads(meta_path.read_text())
    meta["weights_sha256"] = hashlib.sha256(new).hexdigest()
    meta_path.write_text(json.dumps(meta))
    _reseal(directory)


def _edit_meta(directory, seed, **changes):
    path = directory / f"seed-{seed}.json"
    meta = json.loads(path.read_text())
    meta.update(changes)
    path.write_text(json.dumps(meta))
    _reseal(directory)


def test_the_weights_must_be_the_sibling_file_the_json_names(saved, paper, tmp_path):
    elsewhere = tmp_path / "elsewhere.safetensors"
    elsewhere.write_bytes((saved / "seed-2.safetensors").read_bytes())
    for name in ["../elsewhere.safetensors", str(elsewhere), "seed-5.safetensors"]:
        _edit_meta(saved, 2, weights=name)
        with pytest.raises(net.CheckpointError, match=r"must be the file seed-2\.safetensors"):
            net.load_checkpoint(saved, paper, 2)


def test_a_flipped_bit_in_the_weights_is_found(saved, paper):
    weights = saved / "seed-2.safetensors"
    data = bytearray(weights.read_bytes())
    data[-3] ^= 0x10  # a low bit of the last weight: it still loads as a number
    weights.write_bytes(bytes(data))
    with pytest.raises(net.CheckpointError, match="SHA-256 differs"):
        net.load_checkpoint(saved, paper, 2)


def test_transposed_weights_are_found(saved, paper):
    weights = saved / "seed-2.safetensors"
    from safetensors import safe_open
    from safetensors.torch import save

    with safe_open(weights, framework="pt") as handle:
        tag = handle.metadata()
        tensors = {name: handle.get_tensor(name) for name in handle.keys()}  # noqa: SIM118
    assert tensors["output.weight"].shape[0] == tensors["output.weight"].shape[1]
    tensors["output.weight"] = tensors["output.weight"].T.contiguous()
    weights.write_bytes(save(tensors, metadata=tag))
    with pytest.raises(net.CheckpointError, match="SHA-256 differs"):
        net.load_checkpoint(saved, paper, 2)


@pytest.mark.parametrize(
    ("hidden", "message"),
    [(10**12, "config.hidden: Input should be less than or equal to 10000"), (10_000, "expected")],
)
def test_a_huge_shape_is_refused_before_anything_is_allocated(saved, paper, hidden, message):
    config = json.loads((saved / "seed-2.json").read_text())["config"]
    _edit_meta(saved, 2, config={**config, "hidden": hidden})
    with pytest.raises(net.CheckpointError, match=message):
        net.load_checkpoint(saved, paper, 2)


def _craft_header(directory, seed, change):
    """Rewrite the header of seed's weights with ``change(header)``, the JSON's hash to match."""
    weights = directory / f"seed-{seed}.safetensors"
    data = weights.read_bytes()
    (length,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8 : 8 + length])
    change(header)
    text = json.dumps(header).encode()
    crafted = struct.pack("<Q", len(text)) + text + data[8 + length :]
    weights.write_bytes(crafted)
    _edit_meta(directory, seed, weights_sha256=hashlib.sha256(crafted).hexdigest())


@pytest.mark.parametrize(
    ("shape", "message"),
    [
        ([10**9, 10**9], "its data is not as long as its header says"),
        ([14, 8], r"tensors \{.*'hidden.weight': \(14, 8\).*expected"),
    ],
)
def test_a_header_declaring_other_shapes_is_refused(saved, paper, shape, message):
    _craft_header(saved, 2, lambda header: header["hidden.weight"].update(shape=shape))
    with pytest.raises(net.CheckpointError, match=message):
        net.load_checkpoint(saved, paper, 2)


def test_non_finite_weights_are_refused_when_read(saved, paper):
    def poison(tensors):
        tensors["output.bias"][0] = float("nan")
        return tensors

    _rewrite_weights(saved, 2, poison)
    with pytest.raises(net.CheckpointError, match="not all finite"):
        net.load_checkpoint(saved, paper, 2)


def test_non_finite_results_in_the_json_are_refused(saved, paper):
    path = saved / "seed-2.json"
    text = path.read_text()
    meta = json.loads(text)
    rmse = json.dumps(meta["levels"][0]["final_rmse"])
    path.write_text(text.replace(f'"final_rmse": {rmse}', '"final_rmse": NaN', 1))
    _reseal(saved)
    with pytest.raises(net.CheckpointError, match="final_rmse"):
        net.load_checkpoint(saved, paper, 2)


def test_non_finite_weights_are_refused_when_written(run, tmp_path):
    weights = {name: array.copy() for name, array in run.weights.items()}
    weights["hidden.weight"][1, 0, 0] = float("inf")
    diverged = dataclasses.replace(run, weights=weights)
    with pytest.raises(net.CheckpointError, match="weights of seed 5 are not finite"):
        net.save_checkpoint(diverged, tmp_path / "out")


def test_weights_of_another_seed_are_found_even_with_a_matching_hash(saved, paper):
    other = (saved / "seed-5.safetensors").read_bytes()
    (saved / "seed-2.safetensors").write_bytes(other)
    _edit_meta(saved, 2, weights_sha256=hashlib.sha256(other).hexdigest())
    with pytest.raises(net.CheckpointError, match="the weights belong to another checkpoint"):
        net.load_checkpoint(saved, paper, 2)
