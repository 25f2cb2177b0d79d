"""kb evaluate: success rates over seeds and randomised scenes, the same for any number of
workers; and the loaded world reused between episodes exactly as if it were new."""

import json
import math
import sys

import numpy as np
import pytest

import kb
from groundwork.app.evaluate import Job, Rate, evaluate, markdown, run_jobs
from groundwork.cli import cli
from groundwork.errors import InputError, MissingPackageError, UsageError
from sim import RunOptions, Scene, SceneObject, Simulator, Table, assets, simulate
from sim.scene_ranges import ObjectRanges, SceneRanges, load_scene_ranges


def test_an_episode_on_a_reused_world_is_the_episode_of_a_new_world():
    plan = ["grasp", "push", "release", "smile", "stop"]
    fresh = simulate(plan, RunOptions(seed=7, trajectory=True))
    other = Scene(object=SceneObject(shape="cylinder", size=0.07, mass=0.4, friction=0.5))
    with Simulator() as simulator:
        simulator.run(["grasp", "pull", "frown"], seed=3, scene=other)
        reused = simulator.run(plan, seed=7, trajectory=True)
    assert reused.actions == fresh.actions
    assert np.array_equal(reused.trajectory.joints, fresh.trajectory.joints)
    assert np.array_equal(reused.trajectory.object, fresh.trajectory.object)


def test_the_settled_state_cached_at_the_first_run_gives_every_later_run(tmp_path, monkeypatch):
    monkeypatch.setenv(assets.CACHE_VARIABLE, str(tmp_path))
    first = simulate(["grasp", "stop"], RunOptions(robot="panda", seed=2, trajectory=True))
    assert len(list((tmp_path / "settled").glob("*.bullet"))) == 1
    later = simulate(["grasp", "stop"], RunOptions(robot="panda", seed=2, trajectory=True))
    assert first.actions == later.actions
    assert np.array_equal(first.trajectory.joints, later.trajectory.joints)


def test_a_simulator_refuses_a_scene_with_another_table():
    with Simulator() as simulator, pytest.raises(UsageError, match="keeps the table"):
        simulator.run(["stop"], scene=Scene(table=Table(height=0.7)))


def _wilson(k, n, z=1.959963984540054):
    centre = (k + z * z / 2) / (n + z * z)
    half = z * math.sqrt(k * (n - k) / n + z * z / 4) / (n + z * z)
    return (round(centre - half, 3), round(centre + half, 3))


@pytest.mark.parametrize(("k", "n"), [(0, 10), (9, 10), (100, 100), (57, 100)])
def test_rates_carry_the_wilson_interval(k, n):
    assert Rate(k, n).interval == _wilson(k, n)


def test_seed_k_draws_the_same_scene_within_its_ranges():
    ranges = SceneRanges(object=ObjectRanges(shapes=("cube", "sphere"), mass=(0.1, 0.2)))
    scenes = [ranges.draw(seed) for seed in range(30)]
    assert scenes == [ranges.draw(seed) for seed in range(30)]
    assert len({scene.object.mass for scene in scenes}) == 30
    assert all(0.1 <= scene.object.mass <= 0.2 for scene in scenes)
    assert {scene.object.shape for scene in scenes} == {"cube", "sphere"}


def test_a_scene_ranges_file_is_checked_with_lines(tmp_path):
    path = tmp_path / "ranges.yaml"
    path.write_text("object:\n  mass: [0.3, 0.1]\n  sise: [0.04, 0.05]\n")
    with pytest.raises(InputError) as caught:
        load_scene_ranges(path)
    message = str(caught.value)
    assert f"{path}:3" in message and "sise" in message and "size" in message
    path.write_text("object:\n  friction: [0.2, 0.4]\n")
    assert load_scene_ranges(path).object.friction == (0.2, 0.4)


def test_episodes_give_the_same_results_in_any_order_on_one_robot():
    ranges = SceneRanges()
    jobs = [
        Job(i, "W", seed, plan, ranges.draw(seed))
        for i, (seed, plan) in enumerate([(0, ("grasp", "stop")), (1, ("push",)), (2, ("pull",))])
    ]
    with Simulator() as simulator:
        forward = run_jobs(simulator, jobs)
    with Simulator() as simulator:
        backward = run_jobs(simulator, jobs[::-1])
    assert forward == backward[::-1]


def test_failures_are_counted_by_reason():
    far = SceneRanges(object=ObjectRanges(region={"x": (0.56, 0.6), "y": (0.3, 0.35)}))
    report = evaluate(kb.load(), words=["GRASP"], seeds=2, ranges=far, workers=1)
    word = report.words[0]
    assert (word.word_rate.successes, word.word_rate.trials) == (0, 2)
    assert sum(word.failures.values()) == 2
    assert all(reason.startswith("grasp: ") and "reach" in reason for reason in word.failures)
    assert report.levels[0].programs["grasp"].successes == 0


def test_without_ray_several_workers_are_refused_with_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(MissingPackageError, match=r"groundwork-transfer\[cluster\]"):
        evaluate(kb.load(), words=["SMILE"], seeds=1, workers=2)


def test_kb_evaluate_writes_its_reports(runner, tmp_path):
    out = tmp_path / "eval"
    args = ["evaluate", "--words", "SMILE,KEEP", "--seeds", "2", "--workers", "1", "--out"]
    result = runner.invoke(cli, [*args, str(out)])
    assert result.exit_code == 0, result.output
    data = json.loads((out / "report.json").read_text())
    assert [word["word"] for word in data["words"]] == ["SMILE", "KEEP"]
    keep = data["words"][1]
    assert keep["plan"] == ["GRASP", "STOP"] and keep["achieved"]["trials"] == 2
    assert [step["motor"] for step in keep["steps"]] == ["grasp", "stop"]
    assert len(data["episodes"]) == 4 and data["run"]["workers"] == 1
    assert "| KEEP | 1 | GRASP STOP |" in (out / "report.md").read_text()
    assert f"wrote {out / 'report.json'}" in result.output
    again = runner.invoke(cli, [*args, str(out)])
    assert again.exit_code == 2 and "--force" in again.output


def test_kb_evaluate_runs_without_ray_by_default_and_prints_json(runner, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # the README's install has no Ray
    out = tmp_path / "eval"
    args = ["evaluate", "--words", "SMILE", "--seeds", "2", "--format", "json", "--out"]
    result = runner.invoke(cli, [*args, str(out)])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)  # stdout is the report alone
    assert data["run"]["workers"] == 1 and data["run"]["ray_start"] is None
    assert data["words"][0]["achieved"]["successes"] == 2
    # Progress where a log reads it (stderr is not a terminal): lines, no escape codes.
    assert "kb: 2/2 episodes" in result.stderr
    assert "\x1b" not in result.output and "\r" not in result.output
    assert f"wrote {out / 'report.json'}" in result.stderr


@pytest.mark.slow
def test_the_report_is_the_same_for_one_worker_and_two_on_ray():
    pytest.importorskip("ray", reason="Ray is the optional extra '.[cluster]'")
    words = ["GIVE", "SMILE", "PICK"]
    alone = evaluate(kb.load(), words=words, seeds=4, workers=1)
    shared = evaluate(kb.load(), words=words, seeds=4, workers=2)
    assert shared.workers == 2
    assert alone.results() == shared.results()


@pytest.mark.slow
def test_kb_evaluate_clutter_reports_each_word_s_rate_beside_the_single_object_rate(
    runner, tmp_path
):
    out = tmp_path / "eval"
    args = ["evaluate", "--words", "GRASP", "--seeds", "2", "--clutter", "2", "--format", "json"]
    result = runner.invoke(cli, [*args, "--out", str(out)])
    data = json.loads(result.stdout)
    assert data["clutter"] == 2
    (grasp,) = data["words"]
    assert grasp["achieved"]["trials"] == 2 and grasp["cluttered"]["achieved"]["trials"] == 2
    crowded = [episode for episode in data["episodes"] if episode.get("clutter") == 2]
    assert [episode["seed"] for episode in crowded] == [0, 1]
    alone = [episode for episode in data["episodes"] if "clutter" not in episode]
    assert [episode["object"] for episode in alone] == [episode["object"] for episode in crowded]
    assert "with 2 more objects |" in (out / "report.md").read_text()
    assert "kb: 4/4 episodes" in result.stderr


def test_a_clutter_with_no_room_on_the_table_is_refused():
    with pytest.raises(UsageError, match="no room on the table for 80 more objects"):
        evaluate(kb.load(), words=["SMILE"], seeds=1, clutter=80)


def test_one_more_object_is_said_in_the_singular():
    report = markdown(evaluate(kb.load(), words=["SMILE"], seeds=1, workers=1, clutter=1))
    assert "with 1 more object |" in report and "## Failures with 1 more object\n" in report
