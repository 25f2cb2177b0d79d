"""Scenes with several objects: named, stacked, on the floor; the words act on one of them
and every outcome is judged on the others too."""

import json
from pathlib import Path

import pytest

from groundwork.cli import cli
from groundwork.yamlread import YamlError
from sim import Scene, SceneError, SceneObject, load_scene
from sim.scene_ranges import CLUTTER_GAP, SceneRanges

TWO_CUBES = """\
objects:
  - {name: red, position: [0.26, -0.13]}
  - {name: blue, colour: [0.1, 0.2, 0.9, 1], position: [0.26, -0.065]}
"""
"""Two 5 cm cubes 1.5 cm apart, blue on red's left (the idle arm's side)."""

CUBE_ON_BOX = """\
objects:
  - {name: box, shape: box, sizes: [0.12, 0.12, 0.04], mass: 2.0, position: [0.27, -0.12]}
  - {name: cube, on: box}
"""


def test_objects_are_listed_by_name_and_rest_on_what_they_are_on(scene_file):
    scene = load_scene(scene_file(CUBE_ON_BOX + "  - {name: can, shape: cylinder, size: 0.05,"
                                  " height: 0.1, on: floor, position: [0.1, 0.5]}\n"))
    starts = scene.arrange(0)
    assert scene.names == ("box", "cube", "can")
    assert starts["box"][2] == pytest.approx(scene.table.height + 0.02)
    assert starts["cube"] == pytest.approx((0.27, -0.12, scene.table.height + 0.04 + 0.025))
    assert starts["can"][2] == pytest.approx(0.05)
    assert scene.named("can").extents == (0.05, 0.05, 0.1)


def test_a_ball_is_a_sphere_and_a_box_gives_three_sizes(scene_file):
    assert load_scene(scene_file("object: {shape: ball}\n")).object.shape == "sphere"
    with pytest.raises(YamlError, match=r":1:9: object: a box gives its three sizes"):
        load_scene(scene_file("object: {shape: box}\n"))
    with pytest.raises(YamlError, match="height is a cylinder's"):
        load_scene(scene_file("object: {shape: cube, height: 0.1}\n"))


def test_a_name_given_twice_is_an_error_naming_the_file_and_line(scene_file):
    path = scene_file("table: {height: 0.55}\nobjects:\n  - {name: red}\n  - {name: red}\n")
    with pytest.raises(YamlError) as caught:
        load_scene(path)
    assert str(caught.value).startswith(f"{path}:3:3: objects: objects[1]: the name 'red'")
    assert "given twice (first at objects[0])" in str(caught.value)


def test_a_cycle_or_an_unknown_name_in_on_is_an_error(scene_file):
    cycle = "objects:\n  - {name: a, on: b}\n  - {name: b, on: c}\n  - {name: c, on: a}\n"
    with pytest.raises(YamlError, match=r":2:3: .*in a circle: a on b on c on a"):
        load_scene(scene_file(cycle))
    with pytest.raises(YamlError, match=r"on: 'crate', which is no object .*objects: a, b"):
        load_scene(scene_file("objects:\n  - {name: a}\n  - {name: b, on: crate}\n"))
    with pytest.raises(YamlError, match="has no name"):
        load_scene(scene_file("objects:\n  - {shape: cube}\n"))
    with pytest.raises(YamlError, match=r"either object: .* or objects:"):
        load_scene(scene_file("object: {mass: 0.2}\nobjects: [{name: a}]\n"))


def test_the_one_object_form_is_unchanged(scene_file):
    scene = load_scene(scene_file("object:\n  mass: 0.3\n  position: [0.26, -0.13]\n"))
    assert scene.names == ("object",)
    assert scene.named(None).mass == 0.3
    assert scene.arrange(4) == {"object": (0.26, -0.13, scene.table.height + 0.025)}
    assert load_scene(scene_file("object: null\n")).arrange(0) == {}


def test_an_unknown_object_name_says_which_objects_there_are():
    with pytest.raises(SceneError, match=r"no object 'green' \(its objects: red, blue\)"):
        Scene(objects=(SceneObject(name="red"), SceneObject(name="blue"))).named("green")


def test_kb_run_with_an_unknown_object_exits_2_naming_the_scene_s_objects(runner, scene_file):
    path = scene_file(TWO_CUBES)
    result = runner.invoke(cli, ["run", "GRASP", "--scene", str(path), "--object", "green"])
    assert result.exit_code == 2
    assert f"{path}: the scene has no object 'green' (its objects: red, blue)" in result.output


def test_cluttered_scenes_add_objects_around_the_same_object_apart_and_seeded():
    ranges = SceneRanges()
    alone, crowded = ranges.draw(7), ranges.draw(7, clutter=3)
    assert crowded == ranges.draw(7, clutter=3) != ranges.draw(8, clutter=3)
    assert crowded.names == ("object", "clutter1", "clutter2", "clutter3")
    assert crowded.named("object").model_copy(update={"name": None}) == alone.object
    placed = crowded.placed
    for i, one in enumerate(placed):
        for other in placed[i + 1 :]:
            apart = ((one.position[0] - other.position[0]) ** 2
                     + (one.position[1] - other.position[1]) ** 2) ** 0.5  # fmt: skip
            assert apart >= (one.width + other.width) / 2 + CLUTTER_GAP


def test_the_example_scenes_of_docs_robot_md_load():
    shipped = Path(__file__).resolve().parents[2] / "docs" / "scenes"
    assert load_scene(shipped / "two-cubes.yaml").names == ("red", "blue")
    stacked = load_scene(shipped / "cube-on-box.yaml")
    assert stacked.names == ("box", "cube", "can")
    assert stacked.arrange(0)["cube"][2] == pytest.approx(stacked.table.height + 0.04 + 0.025)


# On the robot.


def _run(scene, target, plan, observers=()):
    from sim.run import Simulator

    with Simulator("icub", scene) as simulator:
        episode = simulator.run(plan, seed=0, target=target, observers=observers)
        moved = {name: simulator.world.client.getBasePositionAndOrientation(body)[0]
                 for name, body in simulator.world.bodies.items()}  # fmt: skip
    return episode, moved


@pytest.mark.slow
def test_grasp_takes_the_named_cube_of_two_1_5_cm_apart_and_the_other_stays_put(scene_file):
    scene = load_scene(scene_file(TWO_CUBES))
    episode, now = _run(scene, "red", ["grasp"])
    (grasp,) = episode.actions
    assert grasp.achieved, grasp.reason
    start = scene.arrange(0)
    assert now["red"][2] > start["red"][2] + 0.03  # lifted
    assert max(abs(a - b) for a, b in zip(now["blue"], start["blue"], strict=True)) < 0.005


@pytest.mark.slow
@pytest.mark.parametrize(
    ("centre", "said"),
    [
        ((0.26, -0.03, 0.575), "the neighbour 'blue' was pushed 3.5 cm"),
        ((0.05, -0.065, 0.025), "the neighbour 'blue' was knocked onto the floor"),
    ],
)
def test_a_grasp_that_disturbs_the_neighbour_fails_saying_what_happened_to_it(
    scene_file, centre, said
):
    from sim.probes import MoveNeighbour

    scene = load_scene(scene_file(TWO_CUBES))
    episode, _ = _run(scene, "red", ["grasp"], [MoveNeighbour("blue", 1.0, centre)])
    (grasp,) = episode.actions
    assert not grasp.achieved
    assert grasp.reason.startswith(f"grasp: {said}")


@pytest.mark.slow
def test_a_word_that_lifts_two_objects_fails_naming_both(scene_file):
    from sim.probes import MoveNeighbour

    scene = load_scene(scene_file(TWO_CUBES))
    baseline, _ = _run(scene, "red", ["grasp"])
    weighing = baseline.actions[0].end - 0.2  # red lifted, held still in the hand
    # From then on blue rides on top of the held red cube, as if it had come up with it.
    episode, _ = _run(scene, "red", ["grasp"], [MoveNeighbour("blue", weighing)])
    (grasp,) = episode.actions
    assert baseline.actions[0].achieved and not grasp.achieved
    assert grasp.reason.startswith("grasp: lifted 'red' with 'blue' ('blue' rose")


@pytest.mark.slow
def test_keep_of_a_cube_on_a_box_holds_the_cube_and_the_box_stays(scene_file):
    scene = load_scene(scene_file(CUBE_ON_BOX))
    episode, now = _run(scene, "cube", ["grasp", "stop"])
    assert episode.achieved, [action.reason for action in episode.actions]
    start = scene.arrange(0)
    assert now["cube"][2] > start["cube"][2] + 0.03
    assert sum((a - b) ** 2 for a, b in zip(now["box"], start["box"], strict=True)) ** 0.5 < 0.01


@pytest.mark.slow
def test_a_cube_taken_from_a_box_is_released_back_onto_it(scene_file):
    scene = load_scene(scene_file(CUBE_ON_BOX))
    episode, now = _run(scene, "cube", ["grasp", "release"])
    grasp, release = episode.actions
    assert grasp.achieved and release.achieved, release.reason
    assert release.reason == "the object is free and at rest on 'box'"
    start = scene.arrange(0)
    assert abs(now["cube"][2] - start["cube"][2]) < 0.005


@pytest.mark.slow
def test_kb_decide_perceives_the_named_object_among_others(runner, scene_file):
    path = scene_file(TWO_CUBES)
    result = runner.invoke(cli, ["decide", "--scene", str(path), "--object", "red",
                                 "--format", "json", "-q"])  # fmt: skip
    data = json.loads(result.output)
    assert data["object"] == "red" and data["true"]["colour"] == [0.85, 0.1, 0.1]
    assert data["perception"]["achieved"], data["perception"]["reason"]
    assert abs(data["perceived"]["size"] - 0.05) < 0.005
    assert data["perceived"]["colour"][0] > 0.5 > data["perceived"]["colour"][2]  # red, not blue
    assert data["decision"] in ("ACCEPT", "REJECT")
    assert result.exit_code == 0, data["episode"]["episode"]["actions"]
