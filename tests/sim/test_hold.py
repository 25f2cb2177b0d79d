"""The hold invariant: from the GRASP that takes the object to the RELEASE that lets it go, the
object must stay in the hand at every step; a probe that moves it out of the hand at a random
instant makes the word fail every time, with the reason saying when and during what."""

import numpy as np
import pytest

from sim.probes import DropProbe, held_span
from sim.run import Simulator

DROP_WORDS = {
    "KEEP": ["grasp", "stop"],
    "ACCEPT": ["grasp", "stop", "smile", "stop"],
    "PICK": ["grasp", "pull", "stop"],
    "GIVE": ["grasp", "push", "release"],
}

SEEDS = (0, 1, 2)
"""The first two of these seeds whose episode achieves the word unprobed are probed (since
sim.exact, PICK's seed 1 fails its STOP unprobed: a finger creeps on the held cube)."""


@pytest.fixture(scope="module")
def icub():
    with Simulator("icub") as simulator:
        yield simulator


@pytest.mark.slow
@pytest.mark.parametrize("word", sorted(DROP_WORDS))
def test_an_object_moved_out_of_the_hand_at_a_random_instant_fails_the_word(icub, word):
    plan = DROP_WORDS[word]
    probed = 0
    for seed in SEEDS:
        unprobed = icub.run(plan, seed=seed)
        span = held_span(unprobed.actions)
        if not unprobed.achieved or span is None:
            continue  # a seed the word fails unprobed (they achieve about 98 %) shows nothing
        probed += 1
        for draw in range(2):
            at = float(np.random.default_rng([seed, draw]).uniform(*span))
            episode = icub.run(plan, seed=seed, observers=[DropProbe(at)])
            assert not episode.achieved, (word, seed, at)
            lost = next(action for action in episode.actions if not action.achieved)
            assert lost.start <= at <= lost.end
            assert "the object" in lost.reason and f"during {lost.name.upper()}" in lost.reason
            # The loss is dated within a few steps of the probe's instant.
            stamp = float(lost.reason.split("at t = ")[1].split(" s")[0])
            assert at <= stamp + 0.005 and stamp - at < 0.05
            # Every later action of the span is judged knowing it.
            later = episode.actions[episode.actions.index(lost) + 1 :]
            assert all(not action.achieved for action in later)
        if probed == 2:
            break
    assert probed == 2, f"{word} achieved unprobed for fewer than 2 of seeds {SEEDS}"


def test_the_held_span_runs_from_the_grasp_to_the_release():
    from sim.episode import ActionRecord

    actions = [
        ActionRecord("grasp", 0.0, 5.0, True, ""),
        ActionRecord("push", 5.0, 7.0, True, ""),
        ActionRecord("release", 7.0, 9.0, True, ""),
    ]
    assert held_span(actions) == (5.0, 7.0)
    assert held_span([ActionRecord("grasp", 0.0, 5.0, False, "")]) is None
