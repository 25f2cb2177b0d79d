"""Face outcomes are judged by what the viewer's eye sees, and the head turns to be seen."""

import numpy as np
import pytest

from sim import Scene, Simulator, simulate
from sim.face import Face
from sim.gaze import Gaze
from sim.programs import MIN_FACE_PIXELS


def _face(episode, name):
    return next(a for a in episode.actions if a.name == name)


def test_the_face_turns_to_the_viewer_even_when_bent_over_the_table():
    # REJECT ends with NEUTRAL after release: the trunk is bent over the table, the face
    # pointing down. The head (and trunk) turn to the viewer first.
    episode = simulate(["frown", "grasp", "push", "release", "neutral"], seed=0)
    neutral = _face(episode, "neutral")
    assert neutral.achieved, neutral.reason
    assert neutral.measured["gaze_error"] < np.radians(5)
    assert neutral.measured["face_pixels"] >= MIN_FACE_PIXELS


def test_a_face_that_does_not_turn_fails_with_the_angle(monkeypatch):
    monkeypatch.setattr(Gaze, "look_at", lambda self, point, description, trunk=False: [])
    episode = simulate(["grasp", "push", "release", "neutral"], seed=0)
    neutral = _face(episode, "neutral")
    assert not neutral.achieved
    assert "degrees away from the viewer" in neutral.reason


def test_a_viewer_behind_the_robot_cannot_see_the_face():
    behind = Scene(viewer=(-1.2, 0.0, 1.0))
    smile = simulate(["smile"], scene=behind).actions[0]
    assert not smile.achieved
    assert smile.measured["face_pixels"] < MIN_FACE_PIXELS
    assert "pixels of hap (needs" in smile.reason


def test_the_wrong_expression_is_seen_as_wrong(monkeypatch):
    shown = Face.show
    monkeypatch.setattr(Face, "show", lambda self, program: shown(self, "frown"))
    smile = simulate(["smile"]).actions[0]
    assert not smile.achieved
    assert "0 pixels of hap" in smile.reason


@pytest.mark.parametrize("robot", ["icub", "panda"])
def test_every_expression_is_seen_face_on(robot):
    episode = simulate(["smile", "frown", "neutral"], robot=robot)
    for action in episode.actions:
        assert action.achieved, action.reason
        assert action.measured["gaze_error"] < np.radians(5)


def test_the_head_looks_at_the_object_while_the_hand_grasps_it():
    with Simulator() as simulator:
        home = simulator.body.gaze.error(simulator.scene.viewer)
        simulator.run(["grasp"], seed=2)
        body, world = simulator.body, simulator.world
        at_object = body.gaze.error(world.object_position())
        at_viewer = body.gaze.error(world.scene.viewer)
    # As far down as the neck goes (the model has no eyes to look the last few degrees).
    assert at_object < np.radians(15)
    assert at_viewer > np.radians(30) > home
