"""Same seed, same result, bit for bit; a seed's network does not depend on its batch."""

import numpy as np
import pytest

import net
from net import kernel
from net.config import TrainingConfig
from net.presentation import Sweeps

SHORT = TrainingConfig(iterations=5000, record_every=250)


def assert_same_network(a: net.TrainingRun, i: int, b: net.TrainingRun, j: int) -> None:
    for name in a.weights:
        assert np.array_equal(a.weights[name][i], b.weights[name][j]), name
    for level_a, level_b in zip(a.levels, b.levels, strict=True):
        assert np.array_equal(level_a.curves[i], level_b.curves[j])
        assert np.array_equal(level_a.retention[i], level_b.retention[j])


@pytest.mark.parametrize("presentation", ["shuffled", "cyclic"])
def test_the_same_seed_gives_the_same_run_bit_for_bit(paper, presentation):
    config = SHORT.model_copy(update={"presentation": presentation})
    first = net.train(paper, config, seeds=[4])
    again = net.train(paper, config, seeds=[4])
    assert_same_network(first, 0, again, 0)


@pytest.mark.parametrize("rehearse", [False, True])
def test_seed_k_of_a_batch_equals_seed_k_alone(four_levels, rehearse):
    config = SHORT.model_copy(update={"rehearse": rehearse})
    batch = net.train(four_levels, config, seeds=[3, 8, 21])
    for k, seed in enumerate(batch.seeds):
        assert_same_network(batch, k, net.train(four_levels, config, seeds=[seed]), 0)


def test_different_seeds_give_different_networks(paper):
    run = net.train(paper, SHORT, seeds=[0, 1])
    assert not np.array_equal(run.weights["hidden.weight"][0], run.weights["hidden.weight"][1])


def test_recording_the_curves_does_not_change_training(paper):
    often = net.train(paper, SHORT.model_copy(update={"record_every": 7}), seeds=[2])
    rarely = net.train(paper, SHORT.model_copy(update={"record_every": 5000}), seeds=[2])
    for name in often.weights:
        assert np.array_equal(often.weights[name], rarely.weights[name])


def test_shuffled_sweeps_are_permutations_and_do_not_depend_on_chunking():
    whole = Sweeps("shuffled", [np.random.default_rng(9)], 5).take(23)[0]
    sweeps = Sweeps("shuffled", [np.random.default_rng(9)], 5)
    pieces = np.concatenate([sweeps.take(n)[0] for n in (1, 7, 2, 13)])
    assert np.array_equal(whole, pieces)
    for start in range(0, 20, 5):
        assert sorted(whole[start : start + 5]) == [0, 1, 2, 3, 4]
    assert len({tuple(whole[s : s + 5]) for s in range(0, 20, 5)}) > 1


@pytest.mark.parametrize("model", ["mlp", "recurrent"])
def test_two_worker_processes_give_the_same_run(four_levels, model):
    config = net.TrainingConfig(model=model, iterations=500)
    alone = net.train(four_levels, config, seeds=range(5))
    shared = net.train(four_levels, config, seeds=range(5), workers=2)
    assert shared.seeds == alone.seeds
    for name, weights in alone.weights.items():
        assert np.array_equal(weights, shared.weights[name])
    for ours, theirs in zip(alone.levels, shared.levels, strict=True):
        assert np.array_equal(ours.curves, theirs.curves)
        assert all(map(np.array_equal, ours.exact_sequence, theirs.exact_sequence))


@pytest.mark.parametrize("model", ["mlp", "recurrent"])
def test_seed_k_of_a_batch_of_many_blocks_equals_seed_k_alone(paper, model):
    """A batch wider than the kernel's SIMD lanes (two blocks, the second padded; for the
    recurrent network, lanes presenting sequences of different lengths) against each seed
    computed alone, where the compiled loops run on one lane."""
    config = TrainingConfig(model=model, iterations=300, record_every=50, rehearse=True)
    seeds = [kernel.WIDTHS[-1] + 3, 0, *range(2, kernel.WIDTHS[-1] + 3)]
    batch = net.train(paper, config, seeds=seeds)
    for k in (0, 1, kernel.WIDTHS[-1] - 1, kernel.WIDTHS[-1] + 1):
        assert_same_network(batch, k, net.train(paper, config, seeds=[seeds[k]]), 0)
