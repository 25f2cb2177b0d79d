"""The robot at a real table: the probes of issue 24 (a cube at the wrap's bound, an object
near the table's edge reached with a lean, a held push to the far edge, an object on the
floor), each behaving as stated and saying what physically happened."""

import pytest

from sim import Scene, SceneObject, Table
from sim.embodiment import Unreachable
from sim.run import Simulator


class IdleArmOnTable:
    """Observer: the largest force (N) of the idle arm on the table over the episode."""

    def __init__(self) -> None:
        self.peak = 0.0

    def observe(self, world, body) -> None:
        links = set(body.idle_links)
        points = world.client.getContactPoints(body.body, world.table)
        force = sum(point[9] for point in points if point[3] in links)
        self.peak = max(self.peak, force)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_a_cube_at_the_wraps_bound_is_kept(seed):
    scene = Scene(object=SceneObject(size=0.048))
    with Simulator("icub", scene) as simulator:
        episode = simulator.run(["grasp", "stop"], seed=seed)
    for action in episode.actions:
        assert action.achieved, action.reason


@pytest.mark.slow
@pytest.mark.parametrize("position", [(0.14, 0.0), (0.15, -0.15)])
def test_a_ball_near_the_robots_edge_is_reached_leaning_with_the_idle_arm_clear(position):
    # Leaning to its limit for these, the trunk used to press the idle forearm onto the table
    # (about 200 N) and STOP failed on the elbow's stick-slip.
    scene = Scene(object=SceneObject(shape="sphere", position=position))
    contact = IdleArmOnTable()
    with Simulator("icub", scene) as simulator:
        episode = simulator.run(["grasp", "stop"], seed=0, observers=[contact])
    for action in episode.actions:
        assert action.achieved, action.reason
    assert contact.peak == 0.0


def test_a_posture_that_brings_the_idle_arm_onto_the_table_is_refused():
    from sim.embodiment import Step

    with Simulator("icub") as simulator:
        body = simulator.body
        scene = Scene(object=SceneObject(position=(0.26, -0.13)))
        simulator.body.restart(scene, scene.arrange(0))
        # The idle arm reaching forward and down, into the table top.
        for name, value in {"l_shoulder_pitch": -0.3, "l_shoulder_roll": 0.1,
                            "l_elbow": 0.3}.items():  # fmt: skip
            body.targets[body.index[name]] = value
        here = body.kinematics.tool_pose(body.targets)
        with pytest.raises(Unreachable, match="the idle arm would touch the table"):
            body.plan([Step("stay", here)])


@pytest.mark.slow
def test_a_held_push_is_refused_where_the_table_leaves_no_room_and_the_cube_stays_on_it():
    # The far edge 4 cm beyond the cube: slid 9 cm (or even the 5 needed) it would be let go
    # hanging over the edge and fall to the floor.
    scene = Scene(table=Table(size=(0.3, 0.8)), object=SceneObject(position=(0.38, -0.13)))
    with Simulator("icub", scene) as simulator:
        grasp, push, release = simulator.run(["grasp", "push", "release"], seed=0).actions
    assert grasp.achieved, grasp.reason
    assert not push.achieved
    assert "edge" in push.reason and "cm beyond the object" in push.reason
    assert release.achieved, release.reason  # set down on the table, not dropped off it


@pytest.mark.slow
def test_a_held_push_near_the_far_edge_slides_only_as_far_as_leaves_it_supported():
    scene = Scene(table=Table(size=(0.4, 0.8)), object=SceneObject(position=(0.40, -0.13)))
    with Simulator("icub", scene) as simulator:
        episode = simulator.run(["grasp", "push", "release"], seed=0)
        x = simulator.world.object_position()[0]
    for action in episode.actions:
        assert action.achieved, action.reason
    far = scene.table.near_edge + scene.table.size[0]
    assert far - x >= scene.object.size / 2 + 0.005


class ToTheFloor:
    """Observer: puts the object on the floor beside the table before anything runs."""

    def __init__(self) -> None:
        self.done = False

    def observe(self, world, body) -> None:
        if not self.done:
            world.client.resetBasePositionAndOrientation(world.object, (0.3, 0.6, 0.03),
                                                         (0, 0, 0, 1))  # fmt: skip
            self.done = True


@pytest.mark.slow
@pytest.mark.parametrize("program", ["grasp", "push", "pull"])
def test_an_object_on_the_floor_is_said_to_be_on_the_floor_not_out_of_reach(program):
    with Simulator("icub") as simulator:
        (action,) = simulator.run([program], seed=0, observers=[ToTheFloor()]).actions
    assert not action.achieved
    assert "on the floor" in action.reason and "reach" not in action.reason
