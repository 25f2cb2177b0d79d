"""PERCEIVE measures the object with the robot's own camera and by lifting it: its errors stay
within stated bounds on catalogue objects, and what it cannot do it says, without a guess."""

import pytest

from groundwork.app.decide import perceive, scene_of
from kb.objects import load_catalogue
from sim import RunOptions, Scene, SceneObject, simulate
from sim.outcome import REST_SPEED
from sim.perception import put_back
from sim.world import World

CATALOGUE = load_catalogue()
BOUNDS = {"mass": 0.02, "size": 0.003, "colour": 0.1}
"""kg, m, and per RGB channel: the largest errors allowed."""


def check_within_bounds(name: str, robot: str, seed: int = 1) -> None:
    obj = CATALOGUE[name]
    perception = perceive(scene_of(obj), RunOptions(robot=robot, seed=seed))
    assert perception.failure is None, perception.failure
    seen = perception.features
    assert seen.shape == obj.shape
    assert abs(seen.mass - obj.mass) < BOUNDS["mass"]
    assert abs(seen.size - obj.size) < BOUNDS["size"]
    assert max(abs(a - b) for a, b in zip(seen.colour, obj.colour, strict=True)) < BOUNDS["colour"]


@pytest.mark.parametrize("name", ["LIGHT_PINK_BALL", "HEAVY_BLUE_BLOCK", "BROWN_CAN"])
def test_the_panda_measures_catalogue_objects_within_bounds(name):
    check_within_bounds(name, "panda")


@pytest.mark.parametrize("name", ["RED_BALL", "LIGHT_GREEN_CAN"])
def test_icub_measures_catalogue_objects_within_bounds(name):
    check_within_bounds(name, "icub")


@pytest.mark.slow
@pytest.mark.parametrize(
    "name",
    # small balls (wrap grasp), the biggest (power grasp), a small cube (wrapped square on), a
    # can and a large cube (the diagonal grasp), the heaviest ball
    ["SMALL_BROWN_BALL", "SMALL_CRIMSON_BALL", "WHITE_BALL_2", "PURPLE_BLOCK_2",
     "HEAVY_BROWN_CAN", "BIG_TEAL_BLOCK", "HEAVY_RED_BALL"],
)  # fmt: skip
def test_icub_fingers_weigh_spheres_cylinders_and_cubes_small_and_large(name):
    check_within_bounds(name, "icub")


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("name", ["LIGHT_WHITE_BALL", "SMALL_PINK_BALL", "BIG_BROWN_BALL"])
def test_icub_weighs_the_smallest_and_the_6_cm_balls_wherever_placed(name, seed):
    # The 3.5-3.7 cm balls were pushed out of the wrap (the thumb wall pressed on the table
    # tipped the hand), the 6.1 cm ball knocked out of the power grasp (a fast descent), at
    # one robot seed or another.
    check_within_bounds(name, "icub", seed)


@pytest.mark.slow
@pytest.mark.parametrize(("friction", "mass"), [(0.0, 0.2), (0.8, 100.0)])
def test_icub_fingers_cannot_weigh_a_frictionless_or_a_100_kg_ball(friction, mass):
    ball = Scene(object=SceneObject(shape="sphere", size=0.05, mass=mass, friction=friction))
    perception = perceive(ball, RunOptions(robot="icub", seed=0))
    assert perception.features is None
    assert "cannot lift the object to weigh it" in perception.failure


def test_the_outcome_says_what_was_measured():
    action = simulate(["perceive"], RunOptions(robot="panda", seed=0)).actions[0]
    assert action.achieved
    assert action.reason.startswith("measured mass 0.10 kg, colour (0.8")
    assert action.reason.endswith("cube, 5.0 cm")


def test_an_object_out_of_reach_is_not_weighed_and_perception_says_why():
    far = Scene(object=SceneObject(position=(0.61, 0.05), mass=0.2))  # seen, not reached
    perception = perceive(far, RunOptions(robot="icub", seed=0))
    assert perception.features is None
    assert "cannot lift the object to weigh it" in perception.failure
    assert not perception.episode.achieved


def test_an_object_that_slips_from_the_fingers_is_not_weighed():
    slippery = Scene(object=SceneObject(mass=1.8, friction=0.05))
    perception = perceive(slippery, RunOptions(robot="panda", seed=0))
    assert perception.features is None
    assert "cannot lift" in perception.failure


def test_icub_weighs_with_either_hand():
    obj = CATALOGUE["HEAVY_BLUE_BLOCK"]
    for hand in ("fingers", "magnet"):
        perception = perceive(scene_of(obj), RunOptions(robot="icub", seed=0, hand=hand))
        assert perception.failure is None, (hand, perception.failure)
        assert abs(perception.features.mass - obj.mass) < BOUNDS["mass"], hand


@pytest.mark.parametrize("speed", [0.015, 0.0])
def test_a_ball_still_rolling_after_perceive_is_put_back_as_the_outcomes_judge_rest(speed):
    # Rolling at 1.5 cm/s is not at rest for RELEASE (below 1 cm/s): nor for putting it back.
    ball = Scene(
        object=SceneObject(shape="sphere", size=0.035, mass=0.12, position=(0.26, -0.13))
    )
    world = World(ball, ball.arrange(0))
    try:
        world.client.resetBaseVelocity(world.object, (speed, 0.0, 0.0), (0.0, speed / 0.0175, 0.0))
        note = put_back(world, (0.30, -0.10))
        if speed < REST_SPEED:
            assert note is None
        else:
            assert note is not None and f"still moving at {speed:.3f} m/s" in note
            assert tuple(world.object_position()[:2]) == pytest.approx((0.30, -0.10))
    finally:
        world.close()
