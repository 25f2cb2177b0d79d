"""Readings of the paper: every open choice a config option, each reading judged by the paper's
three claims over seeds, the default named for what it is."""

import numpy as np
import pytest

import kb
import net
from groundwork.yamlread import YamlError
from kb.load import shipped_lexicon_dir
from net.readings import CLAIMS, DEFAULT_GRID, describe, grid, judge, load_grid
from net.stuck import Proportion
from net.transfer import level_patterns

SHORT = net.TrainingConfig(iterations=3000)


def test_the_default_reading_is_named_for_what_it_is():
    assert describe(net.TrainingConfig()) == "no re-presentation, union targets"
    assert all("published" not in describe(reading.config) for reading in grid())


def test_the_default_grid_varies_every_open_choice():
    configs = [reading.config for reading in grid()]
    for field, value in [
        ("rehearse", True),
        ("combine", "mean"),
        ("combine", "steps"),
        ("bias", False),
        ("rmse", "words"),
        ("iteration", "sweep"),
    ]:
        assert any(getattr(config, field) == value for config in configs), field
    assert len(DEFAULT_GRID) == len({describe(config) for config in configs})


def test_wilson_intervals_match_the_issues_figures():
    # 35 of 1,000 seeds stuck at HG1: 3.5 % [2.5-4.8]; 92 of 1,000: 9.2 % [7.6-11.2].
    assert (round(Proportion(35, 1000).low, 3), round(Proportion(35, 1000).high, 3)) == (
        0.025, 0.048
    )  # fmt: skip
    assert (round(Proportion(92, 1000).low, 3), round(Proportion(92, 1000).high, 3)) == (
        0.076, 0.112
    )  # fmt: skip
    assert Proportion(0, 20).low == 0.0 and Proportion(20, 20).high == 1.0


def test_without_rehearsal_a_grasp_free_hg2_word_gets_wrong_targets():
    # Every HG1 word of the paper's lexicon has GRASP: HG1 drives GRASP up for every input, so
    # an HG2 target taken afterwards has GRASP on whatever its description says. A GRASP-free
    # HG2 word (GREET is NOD and SMILE, NOD is STOP and NEUTRAL) shows it.
    text = kb.default_lexicon().read_text(encoding="utf-8")
    added = "words:\n  NOD: STOP and NEUTRAL\n  GREET: NOD and SMILE\n"
    base = kb.loads(text.replace("words:\n", added))
    greet = base.levels[2].words.index("GREET")
    plain = net.train(base, net.TrainingConfig(), seeds=range(10)).levels[2]
    rehearsed = net.train(base, net.TrainingConfig(rehearse=True), seeds=range(10)).levels[2]
    assert plain.target_exact[:, greet].mean() <= 0.5  # measured 0.3
    grasp = base.names.index("GRASP")
    assert (plain.targets[:, greet, grasp] > 0.5).mean() >= 0.5
    assert rehearsed.target_exact[:, greet].all()


def test_steps_train_each_description_word_as_its_own_pattern(two_levels):
    def activate(units: np.ndarray) -> np.ndarray:  # a network that knows its primitives
        return np.eye(3)[None, units]

    made = level_patterns(two_levels, ["KEEP"], activate, "steps")
    assert made.inputs.tolist() == [3, 3]  # KEEP twice: once for GRASP, once for STOP
    assert made.targets[0].tolist() == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    run = net.train(two_levels, SHORT.model_copy(update={"combine": "steps"}), seeds=range(3))
    keep = run.levels[1].outputs[:, 0]
    # Two targets for one input: the network settles between them, each unit half on.
    assert np.allclose(keep[:, :2], 0.5, atol=0.05)
    assert run.levels[1].final_rmse.min() > 0.2  # the conflict cannot be learned away


def test_no_bias_units_leave_every_bias_at_zero(two_levels):
    run = net.train(two_levels, SHORT.model_copy(update={"bias": False}), seeds=range(2))
    assert not run.weights["hidden.bias"].any() and not run.weights["output.bias"].any()
    assert run.network(0).active_primitives("KEEP") == ("GRASP", "STOP")


def test_an_iteration_as_a_sweep_presents_every_pattern_once():
    base = kb.loads("primitives: {GRASP: grasp, STOP: stop, SMILE: smile}")
    swept = net.train(base, net.TrainingConfig(iteration="sweep", iterations=200), seeds=[4])
    presented = net.train(base, net.TrainingConfig(iterations=600), seeds=[4])
    for name, weights in swept.weights.items():
        assert np.array_equal(weights, presented.weights[name]), name


def test_judging_the_default_reading_finds_the_primitives_undone(paper):
    reading = grid({"union": {}})[0]
    run = net.train(paper, reading.config, seeds=range(6))
    verdict = judge(paper, reading, run)
    assert list(verdict.claims) == list(CLAIMS)
    assert verdict.claims["all learned"].count == 0  # BG is undone by HG1 and HG2
    assert "all learned" in verdict.breaks and not verdict.consistent
    assert verdict.claims["Table I"] is not None  # the paper's words at the paper's stages


def test_readings_that_differ_only_in_measurement_share_a_run(paper):
    readings = grid({"units": {}, "words": {"rmse": "words"}})
    run = net.train(paper, readings[0].config, seeds=range(3))
    units, words = (judge(paper, reading, run) for reading in readings)
    ratio = words.stages["BG"]["median"] / units.stages["BG"]["median"]
    assert ratio == pytest.approx(np.sqrt(8))


def test_a_grid_file_names_readings_and_reports_bad_entries_by_line(tmp_path):
    path = tmp_path / "grid.yaml"
    path.write_text("plain: {}\nrehearsed: {rehearse: true, combine: steps}\n")
    assert [(r.name, r.config.rehearse, r.config.combine) for r in load_grid(path)] == [
        ("plain", False, "max"),
        ("rehearsed", True, "steps"),
    ]
    path.write_text("plain: {}\nodd: {combyne: mean}\nodd: {hidden: 0}\n")
    with pytest.raises(YamlError) as caught:
        load_grid(path)
    text = str(caught.value)
    assert "grid.yaml:2:7: unknown key 'combyne'" in text  # and every other problem too:
    assert "grid.yaml:3:1: 'odd' is given twice" in text
    path.write_text("- rehearse\n")
    with pytest.raises(YamlError, match=r"grid.yaml:1:1: "):
        load_grid(path)


def test_the_full_grid_file_is_the_default_grid_and_rehearsed_sweeps():
    full = load_grid(shipped_lexicon_dir().parent / "benchmarks" / "grids" / "full.yaml")
    assert [(r.name, r.config) for r in full[:-1]] == [(r.name, r.config) for r in grid()]
    assert (full[-1].config.rehearse, full[-1].config.iteration) == (True, "sweep")
