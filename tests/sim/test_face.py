"""Face outcomes are judged by what the viewer's eye sees, and the head turns to be seen."""

import numpy as np
import pytest

from sim import RunOptions, Scene, Simulator, simulate
from sim.face import Face
from sim.gaze import Gaze
from sim.programs import MIN_FACE_PIXELS


def _face(episode, name):
    return next(a for a in episode.actions if a.name == name)


def test_the_face_turns_to_the_viewer_even_when_bent_over_the_table():
    # REJECT ends with NEUTRAL after release: the trunk is bent over the table, the face
    # pointing down. The head (and trunk) turn to the viewer first.
    episode = simulate(["frown", "grasp", "push", "release", "neutral"], RunOptions(seed=0))
    neutral = _face(episode, "neutral")
    assert neutral.achieved, neutral.reason
    assert neutral.measured["gaze_error"] < np.radians(5)
    assert neutral.measured["face_pixels"] >= MIN_FACE_PIXELS


def test_a_face_that_does_not_turn_fails_with_the_angle(monkeypatch):
    # The head is not turned, but the plan says it will face the viewer.
    monkeypatch.setattr(Gaze, "face", lambda self, point, description, hold_hand: ([], 0.0))
    episode = simulate(["grasp", "push", "release", "neutral"], RunOptions(seed=0))
    neutral = _face(episode, "neutral")
    assert not neutral.achieved
    assert "degrees away from the viewer" in neutral.reason


def test_a_viewer_behind_the_robot_is_refused_before_the_head_turns():
    behind = Scene(viewer=(-1.2, 0.0, 1.0))
    smile = simulate(["smile"], RunOptions(scene=behind)).actions[0]
    assert not smile.achieved
    assert "outside the head's range" in smile.reason
    assert smile.end - smile.start < 0.01  # refused before it ran
    assert smile.measured["gaze_error"] > np.radians(90)


def test_a_face_the_viewer_cannot_see_fails_on_what_the_eye_sees(monkeypatch):
    # The plan says the face will point at the viewer; the head stays turned away.
    monkeypatch.setattr(Gaze, "face", lambda self, point, description, hold_hand: ([], 0.0))
    behind = Scene(viewer=(-1.2, 0.0, 1.0))
    smile = simulate(["smile"], RunOptions(scene=behind)).actions[0]
    assert not smile.achieved
    assert smile.measured["face_pixels"] < MIN_FACE_PIXELS
    assert "pixels of the smile (hap) (needs" in smile.reason


@pytest.mark.slow
@pytest.mark.parametrize("viewer", [(1.0, 0.0, 1.9), (0.8, -0.6, 1.5), (1.0, 0.5, 1.05)])
def test_smile_while_holding_faces_a_viewer_wherever_the_scene_puts_them(viewer):
    # A viewer standing high: the neck alone falls 23 degrees short, the trunk leans back and
    # the arm makes up for it, so the held cube stays in the hand (the hold watch checks it).
    episode = simulate(["grasp", "smile", "stop"], RunOptions(scene=Scene(viewer=viewer)))
    for action in episode.actions:
        assert action.achieved, action.reason
    assert episode.actions[1].measured["gaze_error"] < np.radians(20)


def test_the_wrong_expression_is_seen_as_wrong(monkeypatch):
    shown = Face.show
    monkeypatch.setattr(Face, "show", lambda self, program: shown(self, "frown"))
    smile = simulate(["smile"]).actions[0]
    assert not smile.achieved
    assert "0 pixels of the smile (hap)" in smile.reason


@pytest.mark.parametrize("robot", ["icub", "panda"])
def test_every_expression_is_seen_face_on(robot):
    episode = simulate(["smile", "frown", "neutral"], RunOptions(robot=robot))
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
