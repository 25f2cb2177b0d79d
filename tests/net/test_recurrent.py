"""The recurrent network: its backpropagation through time against torch autograd and
optim.SGD, its forward pass against the RecurrentNet module users see, grounding transfer of
sequences, and the lexicons it refuses."""

import hashlib
import json

import numpy as np
import pytest
import torch

import net
from net.architecture import Patterns
from net.config import TrainingConfig
from net.recurrent import Sequences, joined_sequences, read
from net.recurrent_model import RecurrentNet


def _torch_twin(nets: Sequences, k: int, n_inputs: int, n_primitives: int, config):
    twin = RecurrentNet(
        [f"W{i}" for i in range(n_inputs)], [f"P{o}" for o in range(n_primitives)], config
    )
    twin.load_state_dict({name: torch.from_numpy(w[k]) for name, w in nets.weights().items()})
    sgd = torch.optim.SGD(twin.parameters(), lr=config.learning_rate, momentum=config.momentum)
    return twin, sgd


@pytest.mark.parametrize(
    ("config", "n_inputs", "order_kind"),
    [
        (TrainingConfig(model="recurrent", iterations=60), 7, "shuffled"),
        # A slope other than 1, no biases, and a word left unpresented for long stretches.
        (
            TrainingConfig(
                model="recurrent",
                iterations=60,
                slope=1.7,
                momentum=0.5,
                hidden=5,
                bias=False,
                memory=0.8,
            ),
            12,
            "rare",
        ),
    ],
)
def test_every_update_equals_autograd_through_time_and_sgd_with_momentum(
    config, n_inputs, order_kind
):
    n_primitives, steps, rng = 4, 6, np.random.default_rng(0)
    nets = Sequences([3, 4], n_inputs, n_primitives, steps, config)
    inputs = np.arange(n_inputs)
    targets = rng.random((2, n_inputs, steps, n_primitives + 1))
    lengths = rng.integers(1, steps + 1, (2, n_inputs))
    if order_kind == "rare":
        order = np.where(rng.random((2, 60)) < 0.9, 0, rng.integers(0, n_inputs, (2, 60)))
    else:
        order = rng.integers(0, n_inputs, (2, 60))
    twins = [_torch_twin(nets, k, n_inputs, n_primitives, config) for k in range(2)]
    eye = torch.eye(n_inputs, dtype=torch.float64)
    for step in range(60):
        nets.train(Patterns(inputs, targets, lengths), order[:, step : step + 1])
        weights, velocities = nets.weights(), nets.velocities()
        for k, (twin, sgd) in enumerate(twins):
            pattern = order[k, step]
            length = lengths[k, pattern]
            sgd.zero_grad()
            target = torch.from_numpy(targets[k, pattern, :length])
            output = twin(eye[inputs[pattern]][None], length, target[None])[0]
            loss = 0.5 * ((output - target) ** 2).sum()
            loss.backward()
            if twin.state.weight.grad is None:  # one step: no gradient, momentum goes on
                twin.state.weight.grad = torch.zeros_like(twin.state.weight)
            if not config.bias:
                twin.input.bias.grad = None
                twin.output.bias.grad = None
            sgd.step()
            for name, parameter in twin.named_parameters():
                assert np.abs(parameter.detach().numpy() - weights[name][k]).max() < 1e-9, name
                if name in sgd.state:
                    buffer = sgd.state[parameter]["momentum_buffer"].numpy()
                    assert np.abs(buffer - velocities[name][k]).max() < 1e-9, name


def test_running_on_its_own_equals_the_module_users_hold():
    config = TrainingConfig(model="recurrent", iterations=300, slope=1.3, memory=0.7)
    nets = Sequences([5], 6, 3, 5, config)
    rng = np.random.default_rng(1)
    targets, lengths = rng.random((1, 6, 5, 4)), rng.integers(1, 6, (1, 6))
    nets.train(Patterns(np.arange(6), targets, lengths), rng.integers(0, 6, (1, 300)))
    twin, _ = _torch_twin(nets, 0, 6, 3, config)
    with torch.no_grad():
        expected = twin(torch.eye(6, dtype=torch.float64), 5).numpy()
    np.testing.assert_allclose(nets.outputs(np.arange(6))[0], expected, rtol=0, atol=1e-12)


def test_a_sequence_is_read_up_to_its_end_unit():
    end, a, b = [0, 0, 1], [1, 0, 0], [0, 1, 0]
    outputs = np.array([[a, b, a, end, b], [end, a, a, a, a], [b, b, b, b, b]], dtype=float)
    assert read(outputs, np.full(3, 5)).tolist() == [
        [0, 1, 0, -1, -1],
        [-1, -1, -1, -1, -1],
        [1, 1, 1, 1, 1],
    ]


def test_transfer_joins_the_networks_own_sequences_in_description_order():
    # A network whose GRASP is "GRASP GRASP" (wrong): GIVE's target follows it, not kb expand.
    a, b, end = [0.9, 0.1, 0.0], [0.1, 0.8, 0.1], [0.0, 0.1, 0.7]
    own = np.array([[[a, a, end, b], [b, end, a, a]]])  # (networks, units, steps, outputs)
    targets, lengths = joined_sequences([[0, 1], [1, 0]], lambda units: own[:, units], 6)
    assert lengths.tolist() == [[4, 4]]
    np.testing.assert_array_equal(targets[0, 0, :4], [a, a, b, end])
    np.testing.assert_array_equal(targets[0, 1, :4], [b, a, a, end])
    assert read(targets, lengths).tolist() == [[[0, 0, 1, -1, -1, -1], [1, 0, 0, -1, -1, -1]]]


@pytest.mark.parametrize("rehearse", [False, True])
def test_recurrent_seed_k_of_a_batch_equals_seed_k_alone_and_reruns_are_identical(
    four_levels, rehearse
):
    config = TrainingConfig(model="recurrent", iterations=400, rehearse=rehearse)
    batch = net.train(four_levels, config, seeds=[3, 8])
    alone = net.train(four_levels, config, seeds=[8])
    again = net.train(four_levels, config, seeds=[3, 8])
    for name, weights in batch.weights.items():
        assert np.array_equal(weights[1], alone.weights[name][0])
        assert np.array_equal(weights, again.weights[name])
    for ours, theirs in zip(batch.levels, alone.levels, strict=True):
        assert np.array_equal(ours.curves[1], theirs.curves[0])


def test_the_papers_lexicon_is_produced_in_order(paper):
    run = net.train(paper, TrainingConfig(model="recurrent"), seeds=[0, 1])
    last = run.levels[-1]
    # Measured over seeds 0-7: 98 % of the words exact, in sequence.
    assert np.concatenate(last.exact_sequence, axis=1).mean() >= 0.85
    model = run.network(0)
    assert model.generate("GIVE") == paper.expand("GIVE").sequence == ("GRASP", "PUSH", "RELEASE")
    steps = model.steps("GIVE")
    assert [max(step, key=step.get) for step in steps] == ["GRASP", "PUSH", "RELEASE", "END"]


def test_an_expansion_longer_than_the_maximum_is_refused_before_training(four_levels):
    with pytest.raises(net.ConfigError, match=r"expansion of OFFER is 4 primitives long.*length 3"):
        net.train(four_levels, TrainingConfig(model="recurrent", max_length=3))


def test_a_reading_of_the_2011_network_is_refused_for_the_recurrent_one(four_levels):
    with pytest.raises(net.ConfigError, match="combine: 'mean'"):
        net.train(four_levels, TrainingConfig(model="recurrent", combine="mean"))


def test_a_recurrent_checkpoint_loads_as_a_recurrent_network(four_levels, tmp_path):
    run = net.train(four_levels, TrainingConfig(model="recurrent", iterations=300), seeds=[2])
    net.save_checkpoint(run, tmp_path)
    loaded = net.load_checkpoint(tmp_path, four_levels)
    assert isinstance(loaded, RecurrentNet)
    assert loaded.generate("WELCOME") == run.network(2).generate("WELCOME")
    meta = (tmp_path / "seed-2.json").read_text()
    assert '"architecture": "recurrent"' in meta and '"architecture_version": 1' in meta


@pytest.mark.parametrize(
    ("architecture", "version", "message"),
    [
        ("transformer", 1, r"architecture 'transformer' version 1, which this version .* not know"),
        ("recurrent", 7, r"'recurrent' version 7; this version .* reads 'recurrent' version 1"),
    ],
)  # fmt: skip
def test_an_unknown_architecture_or_version_is_refused_by_name(
    four_levels, tmp_path, architecture, version, message
):
    run = net.train(four_levels, TrainingConfig(model="recurrent", iterations=100), seeds=[0])
    net.save_checkpoint(run, tmp_path)
    path = tmp_path / "seed-0.json"
    text = path.read_text().replace(
        '"architecture": "recurrent"', f'"architecture": "{architecture}"'
    )
    path.write_text(text.replace('"architecture_version": 1', f'"architecture_version": {version}'))
    names = sorted(p.name for p in tmp_path.iterdir() if p.name != "manifest.json")
    hashes = {name: hashlib.sha256((tmp_path / name).read_bytes()).hexdigest() for name in names}
    manifest = {"kind": "checkpoint", "files": hashes}  # as if written so: the manifest agrees
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(net.CheckpointError, match=message):
        net.load_checkpoint(tmp_path, four_levels)
