"""The perceptual pathway: reproducible per seed, independent of the batch, checked against
torch's own gradients and SGD step, and never used with another catalogue than its own."""

import numpy as np
import pytest
import torch

from groundwork import files
from groundwork.app.decide import object_inputs, train_perception
from kb.objects import load_catalogue
from net.errors import CheckpointError
from net.perception import PathwayConfig, train_pathway
from net.perception_checkpoint import load_pathway

FAST = PathwayConfig(iterations=1500)


@pytest.fixture(scope="module")
def catalogue():
    return load_catalogue()


def test_seed_k_of_a_batch_is_seed_k_alone_bit_for_bit(catalogue):
    batch = train_perception(catalogue, [3, 4, 5], FAST).pathway
    alone = train_perception(catalogue, [4], FAST).pathway
    for name, tensor in alone.tensors().items():
        assert np.array_equal(batch.tensors()[name][1], tensor[0]), name
    again = train_perception(catalogue, [3, 4, 5], FAST).pathway
    assert np.array_equal(again.hidden_weight, batch.hidden_weight)


def test_different_seeds_give_different_networks(catalogue):
    run = train_perception(catalogue, [0, 1], FAST).pathway
    assert not np.array_equal(run.hidden_weight[0], run.hidden_weight[1])


def test_each_step_is_torch_sgd_with_momentum_on_half_the_squared_error():
    rng = np.random.default_rng(0)
    x = rng.uniform(0, 1, (3, 8))
    t = np.array([0.9, 0.1, 0.5])
    config = PathwayConfig(iterations=5, hidden=4)
    start = train_pathway(x, t, [7], config.model_copy(update={"learning_rate": 1e-300}))
    trained = train_pathway(x, t, [7], config)
    # The same initial weights (the tiny learning rate leaves them as drawn) and the same order.
    weights = [torch.tensor(w[0], requires_grad=True) for w in start.tensors().values()]
    optimiser = torch.optim.SGD(weights, lr=config.learning_rate, momentum=config.momentum)
    order = np.random.default_rng(np.random.SeedSequence(7).spawn(2)[1])
    presented = np.concatenate([order.permutation(3) for _ in range(2)])[:5]
    for k in presented:
        hw, hb, ow, ob = weights
        hidden = torch.sigmoid(torch.tensor(x[k]) @ hw + hb)
        y = torch.sigmoid(hidden @ ow + ob)
        optimiser.zero_grad()
        (0.5 * (y - t[k]) ** 2).backward()
        optimiser.step()
    for ours, theirs in zip(trained.tensors().values(), weights, strict=True):
        np.testing.assert_allclose(ours[0], theirs.detach().numpy(), rtol=1e-10, atol=1e-12)


def test_trained_on_the_catalogue_it_decides_most_held_out_objects_right(catalogue):
    run = train_perception(catalogue, range(10))
    assert run.held_out_accuracy.mean() >= 0.85
    assert run.held_out_rmse.mean() < 0.1


def test_a_checkpoint_round_trips_and_refuses_another_catalogue(catalogue, tmp_path):
    run = train_perception(catalogue, [2, 3], FAST)
    with files.run_directory(tmp_path / "run", kind="checkpoint") as staging:
        run.save(staging)
    pathway, meta = load_pathway(tmp_path / "run", catalogue.content_hash, 3)
    inputs = object_inputs(catalogue.testing)
    assert np.array_equal(pathway.likeness(inputs)[0], run.pathway.likeness(inputs)[1])
    assert meta.held_out_accuracy == run.held_out_accuracy.tolist()
    with pytest.raises(CheckpointError) as refused:
        load_pathway(tmp_path / "run", "f" * 64)
    assert catalogue.content_hash[:12] in str(refused.value) and "ffffffffffff" in str(
        refused.value
    )
    with pytest.raises(CheckpointError, match="no seed 9"):
        load_pathway(tmp_path / "run", catalogue.content_hash, 9)
    with pytest.raises(CheckpointError, match="no perceptual pathway"):
        load_pathway(tmp_path / "elsewhere", catalogue.content_hash)


def test_a_changed_weights_file_is_refused(catalogue, tmp_path):
    with files.run_directory(tmp_path / "run", kind="checkpoint") as staging:
        train_perception(catalogue, [0], FAST).save(staging)
    weights = tmp_path / "run" / "perception.safetensors"
    data = bytearray(weights.read_bytes())
    data[-1] ^= 1
    weights.write_bytes(bytes(data))
    with pytest.raises(Exception, match="manifest"):
        load_pathway(tmp_path / "run", catalogue.content_hash)
