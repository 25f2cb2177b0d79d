"""Every motor program achieves its physical outcome on its own, from the home posture, and
every word of the paper's lexicon runs end to end with every outcome achieved."""

import numpy as np
import pytest

import kb
from sim import (
    MOTOR_PROGRAM_NAMES,
    ROBOTS,
    RunOptions,
    Scene,
    SceneObject,
    UnknownMotorProgramError,
    simulate,
)

SEEDS = (0, 1, 2, 3, 4)
WORDS = kb.load().names  # the paper's 14 words


def _failures(episode):
    return [(a.name, a.reason) for a in episode.actions if not a.achieved]


@pytest.mark.parametrize("program", MOTOR_PROGRAM_NAMES)
def test_each_program_achieves_its_outcome_from_home(program):
    episode = simulate([program], RunOptions(seed=0))
    assert episode.achieved, _failures(episode)


@pytest.mark.slow
@pytest.mark.parametrize("robot", ROBOTS.names())
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("program", MOTOR_PROGRAM_NAMES)
def test_each_program_achieves_its_outcome_for_five_seeds(program, seed, robot):
    episode = simulate([program], RunOptions(seed=seed, robot=robot))
    assert episode.achieved, _failures(episode)


@pytest.mark.parametrize("word", WORDS)
def test_every_word_of_the_paper_runs_with_every_outcome_achieved(word, word_plans):
    episode = simulate(word_plans[word], RunOptions(seed=0))
    assert [a.name for a in episode.actions] == word_plans[word]
    assert episode.achieved, _failures(episode)


@pytest.mark.slow
@pytest.mark.parametrize("robot", ROBOTS.names())
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("word", WORDS)
def test_every_word_runs_for_five_seeds_on_both_robots(word, seed, robot, word_plans):
    episode = simulate(word_plans[word], RunOptions(seed=seed, robot=robot))
    assert episode.achieved, _failures(episode)


@pytest.mark.slow
def test_self_collision_leaves_the_words_achievable(word_plans):
    for word in ("ACCEPT", "GIVE", "RECEIVE"):
        episode = simulate(word_plans[word], RunOptions(seed=0, self_collision=True))
        assert episode.achieved, (word, _failures(episode))


@pytest.mark.parametrize("word", ["GIVE", "RECEIVE", "PICK"])
def test_the_panda_grasps_by_friction_and_carries_the_object(word, word_plans):
    episode = simulate(word_plans[word], RunOptions(seed=1, robot="panda"))
    assert episode.robot == "panda"
    assert episode.achieved, _failures(episode)


def test_the_paper_has_fourteen_words():
    assert len(WORDS) == 14


def test_push_and_pull_move_the_object_by_five_centimetres_at_least():
    push = simulate(["push"], RunOptions(seed=1)).actions[0]
    pull = simulate(["pull"], RunOptions(seed=1)).actions[0]
    assert push.measured["moved"] >= 0.05
    assert pull.measured["moved"] >= 0.05


def test_grasp_lifts_the_object_with_the_hand():
    episode = simulate(["grasp"], RunOptions(seed=2, trajectory=True))
    record = episode.actions[0]
    assert record.measured["rise"] == pytest.approx(record.measured["hand_rise"], abs=0.005)
    trajectory = episode.trajectory
    assert trajectory is not None and trajectory.object is not None
    assert trajectory.object[-1, 2] - trajectory.object[0, 2] > 0.04


def test_a_missing_object_makes_grasp_fail_with_a_reason():
    episode = simulate(["grasp", "push", "smile"], RunOptions(scene=Scene(object=None)))
    grasp, push, smile = episode.actions
    assert not grasp.achieved and "no object" in grasp.reason
    assert not push.achieved and "no object" in push.reason
    assert smile.achieved  # the episode goes on


def test_an_object_out_of_reach_fails_with_a_reason():
    far = Scene(object=SceneObject(position=(0.58, 0.3)))
    episode = simulate(["grasp"], RunOptions(scene=far))
    assert not episode.achieved
    assert "reach" in episode.actions[0].reason


def test_stop_on_failure_runs_nothing_after_the_first_failure():
    options = RunOptions(scene=Scene(object=None), stop_on_failure=True)
    episode = simulate(["grasp", "smile"], options)
    grasp, smile = episode.actions
    assert not grasp.achieved
    assert not smile.ran and not smile.achieved and "grasp failed" in smile.reason


def test_the_same_seed_gives_the_same_episode_bit_for_bit():
    first = simulate(["grasp", "push", "release"], RunOptions(seed=7, trajectory=True))
    second = simulate(["grasp", "push", "release"], RunOptions(seed=7, trajectory=True))
    assert first.actions == second.actions
    assert first.object_start == second.object_start
    assert first.trajectory is not None and second.trajectory is not None
    assert np.array_equal(first.trajectory.joints, second.trajectory.joints)
    assert np.array_equal(first.trajectory.object, second.trajectory.object)


def test_another_seed_puts_the_object_elsewhere():
    first, second = (simulate([], RunOptions(seed=seed)) for seed in (1, 2))
    assert first.object_start != second.object_start


def test_a_plan_naming_an_unknown_program_is_refused_before_anything_runs():
    with pytest.raises(UnknownMotorProgramError, match="'dance'"):
        simulate(["smile", "dance"])


@pytest.mark.parametrize("robot", ROBOTS.names())
def test_the_hand_clears_the_object_as_the_robot_perceived_it_not_as_the_scene_says(robot):
    from sim.embodiment import Step
    from sim.manipulation import raise_hand
    from sim.run import Simulator

    scene = Scene(object=SceneObject(size=0.05, position=(0.26, -0.13)))
    with Simulator(robot, scene) as simulator:
        body = simulator.body
        body.restart(scene, scene.arrange(0))
        position, orientation = body.kinematics.tool_pose(body.targets)
        position[2] = 0.62  # the hand low over the table, beside the cube
        (down,) = body.plan([Step("lower the hand", (position, orientation))])
        body.targets[down.joints] = down.path[-1]
        heights = []
        for size in (0.05, 0.07):  # what the camera measured of the 5 cm cube
            body.seen = ("cube", size)
            heights.append(raise_hand(body).target[0][2])
    # The hand rises over the object as tall as the robot saw it, whatever the scene says.
    assert heights[1] - heights[0] == pytest.approx(0.02, abs=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize(("word", "achieved"), [("PUSH", True), ("RECEIVE", False)])
def test_icub_reaches_the_whole_randomised_region_leaning_where_the_arm_alone_falls_short(
    word, achieved
):
    # Seeds whose object lies where the arm alone could not reach above the start of the push
    # (0.5-1.4 cm short) or above the pulled cube: the torso turns and leans to reach. What
    # is asserted for RECEIVE is the reach: its GRASP of a 4.4-4.8 cm cube (seed 8) may still
    # drop it, the open band of issue 12 that benchmarks/bench_evaluate.py measures.
    from groundwork.app.evaluate import plan_word
    from sim.run import Simulator
    from sim.scene_ranges import SceneRanges

    ranges = SceneRanges()
    motors = plan_word(kb.load(), word).motors
    with Simulator("icub", ranges.draw(0)) as simulator:
        for seed in (8, 11, 12, 31, 88):
            episode = simulator.run(motors, seed=seed, scene=ranges.draw(seed))
            unreached = [failure for failure in _failures(episode) if "reach" in failure[1]]
            assert not unreached, (seed, unreached)
            assert episode.achieved or not achieved, (seed, _failures(episode))
