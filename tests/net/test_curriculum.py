"""Training level by level: the paper's settings reach the paper's error, any number of levels
train, targets come from the network's own outputs, fidelity is judged by `kb expand`."""

import numpy as np
import pytest

import kb
import net
from net.transfer import COMBINE, expected_primitives, transfer_targets


def _below(run: net.TrainingRun, limit: float = 0.02) -> np.ndarray:
    """(seeds,): whether every level's final RMSE is below ``limit``."""
    return np.stack([level.final_rmse < limit for level in run.levels]).all(axis=0)


def test_the_paper_settings_reach_rmse_below_002_at_every_level_for_most_seeds(paper):
    # Measured: 9 of seeds 0-9 and 90 of seeds 0-99 (the others stay stuck on a plateau).
    run = net.train(paper, net.TrainingConfig(), seeds=range(10))
    assert [level.name for level in run.levels] == ["BG", "HG1", "HG2"]
    assert _below(run).mean() >= 0.7
    assert np.median(run.levels[0].final_rmse) == pytest.approx(0.0058, rel=0.25)


@pytest.mark.slow
def test_over_100_seeds_the_claims_hold_as_measured(paper):
    # Measured over seeds 0-99: every level below 0.02 at the end for 90%; below 0.02 at
    # iteration 5,000 for 100% (BG), 92% (HG1) and 74% (HG2).
    run = net.train(paper, net.TrainingConfig(), seeds=range(100))
    assert _below(run).mean() >= 0.8
    at_5000 = [(level.rmse_at(5000) < 0.02).mean() for level in run.levels]
    assert at_5000[0] == 1.0 and at_5000[1] >= 0.8 and at_5000[2] >= 0.6


def test_a_lexicon_with_four_levels_trains_through_all_four(four_levels):
    run = net.train(four_levels, net.TrainingConfig(), seeds=range(10))
    assert [(level.name, level.level.words) for level in run.levels] == [
        ("BG", ("PUSH", "PULL", "GRASP", "RELEASE", "STOP", "SMILE")),
        ("HG1", ("KEEP", "GIVE")),
        ("HG2", ("ACCEPT", "OFFER")),
        ("HG3", ("WELCOME",)),
    ]
    last = run.levels[-1]
    assert last.retention.shape == (10, 4) and last.fidelity.shape == (10, 4)
    assert (last.final_rmse < 0.02).mean() >= 0.7  # measured 26 of 30 seeds
    assert run.network(0).active_primitives("WELCOME") == ("PULL", "GRASP", "STOP", "SMILE")


def test_fidelity_is_the_active_outputs_against_kb_expand(four_levels):
    run = net.train(four_levels, net.TrainingConfig(iterations=3000), seeds=range(4))
    last = run.levels[-1]
    for k, seed in enumerate(run.seeds):
        model = run.network(seed)
        for level, exact in zip(run.levels, last.exact, strict=True):
            for i, word in enumerate(level.level.words):
                truth = set(model.active_primitives(word)) == set(
                    four_levels.expand(word).primitives
                )
                assert exact[k, i] == truth, (seed, word)
    assert np.array_equal(last.fidelity[:, 0], last.exact[0].mean(axis=1))


def test_expected_primitives_are_the_expansions(four_levels):
    expected = expected_primitives(four_levels, ["WELCOME", "PUSH"])
    outputs = [word.name for word in four_levels.primitives]
    assert [o for o, on in zip(outputs, expected[0], strict=True) if on] == [
        "PULL", "GRASP", "STOP", "SMILE"
    ]  # fmt: skip
    assert expected[1].tolist() == [True] + [False] * 5


def test_transfer_targets_come_from_the_networks_outputs_not_the_expansion(two_levels):
    # A network whose outputs are not one-hot: the targets follow its outputs.
    outputs = np.array([[[0.9, 0.2, 0.1], [0.3, 0.8, 0.4], [0.0, 0.0, 0.7]]])

    def activate(units: np.ndarray) -> np.ndarray:  # input units 0-2: GRASP STOP SMILE
        return outputs[:, units]

    targets = {
        how: transfer_targets(two_levels, ["KEEP"], activate, how)[0, 0].tolist() for how in COMBINE
    }
    # KEEP is GRASP and STOP: the rows of units 0 and 1, combined.
    assert targets["max"] == [0.9, 0.8, 0.4]
    assert targets["mean"] == pytest.approx([0.6, 0.5, 0.25])
    assert targets["sum-clipped"] == pytest.approx([1.0, 1.0, 0.5])


def test_a_trained_level_transfers_the_union_of_its_description(paper):
    run = net.train(paper, net.TrainingConfig(), seeds=[0])
    hg2 = run.levels[2]
    assert hg2.target_exact.all()  # ACCEPT REJECT PICK: targets have exactly their primitives
    assert run.network(0).active_primitives("ACCEPT") == ("GRASP", "STOP", "SMILE")


def test_later_stages_disturb_the_primitives_and_rehearsal_prevents_it(paper):
    plain = net.train(paper, net.TrainingConfig(), seeds=range(5))
    rehearsed = net.train(paper, net.TrainingConfig(rehearse=True), seeds=range(5))
    bg_after_all_plain = plain.levels[-1].retention[:, 0]
    bg_after_all_rehearsed = rehearsed.levels[-1].retention[:, 0]
    assert (bg_after_all_plain > 0.2).all()  # measured 0.45 ± 0.03 over 30 seeds
    assert (bg_after_all_rehearsed < 0.02).all()  # measured 0.0046 ± 0.0008
    assert plain.levels[-1].fidelity[:, 0].mean() < 0.5
    assert rehearsed.levels[-1].fidelity[:, 0].mean() == 1.0


def test_curves_start_at_iteration_zero_and_end_at_the_final_rmse(paper):
    config = net.TrainingConfig(iterations=2000, record_every=500)
    run = net.train(paper, config, seeds=[0, 1])
    level = run.levels[1]
    assert level.iterations.tolist() == [0, 500, 1000, 1500, 2000]
    assert level.curves.shape == (2, 2, 5)
    assert np.array_equal(level.curves[:, :, -1], level.retention)
    assert level.curves[:, 1, 0].min() > level.curves[:, 1, -1].max()  # it learned something
    assert level.rmse_at(1000) is not None and level.rmse_at(1234) is None


def test_progress_is_told_every_iteration(paper):
    done = []
    net.train(paper, net.TrainingConfig(iterations=5000), seeds=[0], progress=done.append)
    assert sum(done) == 3 * 5000 and len(done) > 3


def test_a_lexicon_of_primitives_only_trains_basic_grounding():
    base = kb.loads("primitives: {GRASP: grasp, STOP: stop}\nwords: {HOLD: GRASP}")
    run = net.train(base, net.TrainingConfig(iterations=3000), seeds=[0])
    assert [level.name for level in run.levels] == ["BG", "HG1"]
    assert run.network(0).active_primitives("HOLD") == ("GRASP",)
