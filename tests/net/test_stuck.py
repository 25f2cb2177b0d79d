"""Stuck seeds: found, named (word and unit), counted with intervals, restarted on request."""

import pytest

import kb
import net
from kb.load import shipped_lexicon_dir
from net.stuck import RESTART_STRIDE, find_stuck, train_restarting


def test_a_stuck_seed_is_found_with_the_word_and_the_unit_that_failed(paper):
    # Seed 23 of the shipped lexicon sticks at HG1 with KEEP's STOP unit in the sigmoid's tail.
    run = net.train(paper, net.TrainingConfig(), seeds=[22, 23])
    bg, hg1, _ = find_stuck(run)
    assert bg.stuck.count == 0
    assert [(u.seed, u.word, u.unit) for u in hg1.units] == [(23, "KEEP", "STOP")]
    assert hg1.units[0].logit < -10 and hg1.units[0].target > 0.9
    assert hg1.stuck.fraction == 0.5 and hg1.failures() == {"KEEP/STOP": 1}


def test_restarting_retrains_a_stuck_seed_and_counts_every_restart(paper):
    restarted = train_restarting(paper, net.TrainingConfig(), [22, 23], budget=3)
    assert restarted.run.seeds == (22, 23 + RESTART_STRIDE)
    assert [(r.seed, r.attempt, r.stage, r.word) for r in restarted.restarts] == [
        (23, 0, "HG1", "KEEP")
    ]
    assert restarted.still_stuck == 0
    assert all(stage.stuck.count == 0 for stage in find_stuck(restarted.run))
    again = net.train(paper, net.TrainingConfig(), seeds=[23 + RESTART_STRIDE])
    assert (again.weights["output.weight"][0] == restarted.run.weights["output.weight"][1]).all()


def test_without_a_budget_nothing_is_restarted(paper):
    restarted = train_restarting(paper, net.TrainingConfig(), [23], budget=0)
    assert restarted.restarts == () and restarted.still_stuck == 1


@pytest.mark.slow
def test_stuck_fractions_over_1000_seeds_on_the_original_lexicon():
    # Measured on seeds 0-999, default reading: HG1 35 (3.5 %), HG2 91 (9.1 %); the issue's
    # figures 3.5 % [2.5-4.8] and 9.2 % [7.6-11.2]. The tolerances are those intervals.
    original = kb.load([shipped_lexicon_dir() / "examples" / "stramandinoli2011-original.yaml"])
    stages = find_stuck(net.train(original, net.TrainingConfig(), seeds=range(1000)))
    assert [stage.stage for stage in stages] == ["BG", "HG1", "HG2"]
    assert stages[0].stuck.count == 0
    assert 0.025 <= stages[1].stuck.fraction <= 0.048
    assert 0.076 <= stages[2].stuck.fraction <= 0.112
    reject = sum(n for name, n in stages[2].failures().items() if name.startswith("REJECT/"))
    assert reject / stages[2].stuck.count >= 0.8  # the two expressions REJECT asked for


@pytest.mark.slow
def test_the_revised_reject_sticks_less_at_hg2():
    # Measured: 23 of 1,000 (2.3 % [1.5-3.4]) against 91 with the original REJECT.
    stages = find_stuck(net.train(kb.load(), net.TrainingConfig(), seeds=range(1000)))
    assert stages[2].stuck.high < 0.05
