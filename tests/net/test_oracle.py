"""The engine's hand-written gradients and momentum against torch autograd and optim.SGD, and
its forward pass against the GroundedNet module users see."""

import numpy as np
import pytest
import torch

from net import kernel
from net.architecture import Patterns
from net.config import TrainingConfig
from net.engine import Networks
from net.model import GroundedNet

NAMES = ("hidden.weight", "hidden.bias", "output.weight", "output.bias")


def _torch_twin(nets: Networks, k: int, n_inputs: int, n_outputs: int, config: TrainingConfig):
    """A GroundedNet holding network k's current weights, and SGD with the same momentum."""
    twin = GroundedNet(
        [f"W{i}" for i in range(n_inputs)], [f"P{o}" for o in range(n_outputs)], config
    )
    twin.load_state_dict({name: torch.from_numpy(w[k]) for name, w in nets.weights().items()})
    sgd = torch.optim.SGD(twin.parameters(), lr=config.learning_rate, momentum=config.momentum)
    return twin, sgd


@pytest.mark.parametrize(
    ("config", "n_inputs", "order_kind"),
    [
        (TrainingConfig(iterations=100), 14, "shuffled"),
        # A slope other than 1, and a word left unpresented for long stretches (lazy momentum).
        (TrainingConfig(iterations=100, slope=1.7, momentum=0.5, hidden=5), 30, "rare"),
    ],
)
def test_every_update_equals_autograd_and_sgd_with_momentum(config, n_inputs, order_kind):
    n_outputs = 6
    rng = np.random.default_rng(0)
    nets = Networks([11, 12], n_inputs, n_outputs, config)
    inputs = np.arange(n_inputs)
    targets = rng.random((2, n_inputs, n_outputs))
    if order_kind == "rare":
        order = np.where(rng.random((2, 100)) < 0.9, 0, rng.integers(0, n_inputs, (2, 100)))
    else:
        order = rng.integers(0, n_inputs, (2, 100))
    twins = [_torch_twin(nets, k, n_inputs, n_outputs, config) for k in range(2)]
    eye = torch.eye(n_inputs, dtype=torch.float64)
    for step in range(100):
        nets.train(Patterns(inputs, targets), order[:, step : step + 1])
        weights, velocities = nets.weights(), nets.velocities()
        for k, (twin, sgd) in enumerate(twins):
            pattern = order[k, step]
            sgd.zero_grad()
            output = twin(eye[inputs[pattern]][None])
            loss = 0.5 * ((output - torch.from_numpy(targets[k, pattern])) ** 2).sum()
            loss.backward()
            sgd.step()
            for name, parameter in twin.named_parameters():
                assert np.abs(parameter.detach().numpy() - weights[name][k]).max() < 1e-9
                buffer = sgd.state[parameter]["momentum_buffer"].numpy()
                assert np.abs(buffer - velocities[name][k]).max() < 1e-9


def test_the_engine_forward_pass_is_the_module_forward_pass():
    config = TrainingConfig(iterations=500, slope=1.3)
    nets = Networks([5], 9, 4, config)
    rng = np.random.default_rng(1)
    patterns = Patterns(np.arange(9), rng.random((1, 9, 4)))
    nets.train(patterns, rng.integers(0, 9, (1, 500)))
    twin, _ = _torch_twin(nets, 0, 9, 4, config)
    with torch.no_grad():
        expected = twin(torch.eye(9, dtype=torch.float64)).numpy()
    np.testing.assert_allclose(nets.activations(np.arange(9))[0], expected, rtol=0, atol=1e-12)


def test_weights_start_uniform_within_the_init_range():
    nets = Networks([0], 200, 8, TrainingConfig(init_range=0.5))
    values = np.concatenate([w.ravel() for w in nets.weights().values()])
    assert values.min() >= -0.5 and values.max() <= 0.5
    assert values.min() < -0.45 and values.max() > 0.45
    assert abs(values.mean()) < 0.05


def test_the_kernels_exponential_is_within_two_ulp_of_the_libraries():
    x = np.concatenate(
        [np.linspace(-745, 709, 200_001), np.random.default_rng(0).normal(0, 8, 10**5)]
    )
    ours = np.array([kernel._exp(v) for v in x[::97]])
    exact = np.exp(x[::97])
    ulp = np.spacing(exact)
    normal = exact > np.finfo(np.float64).tiny
    assert np.all(np.abs(ours - exact)[normal] <= 2 * ulp[normal])
    assert kernel._exp(-800.0) == 0.0 and np.isinf(kernel._exp(800.0))
