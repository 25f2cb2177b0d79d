"""The action queue in the manner of iCub's actionPrimitives: push, wait, clear, run."""

import pytest

from sim.errors import UnknownMotorProgramError
from sim.icub import ICub
from sim.queue import WAIT, ActionQueue
from sim.scene import Scene
from sim.world import World


@pytest.fixture
def queue():
    scene = Scene()
    world = World(scene, scene.arrange(0))
    body = ICub(world)
    yield ActionQueue(world, body)
    body.close()
    world.close()


def test_actions_run_in_order_one_after_another(queue):
    queue.push_action("smile")
    queue.push_wait(0.25)
    queue.push_action("frown")
    assert len(queue) == 3
    records = queue.run()
    assert [r.name for r in records] == ["smile", WAIT, "frown"]
    assert all(r.achieved for r in records)
    assert records[1].end - records[1].start == pytest.approx(0.25, abs=1 / 240)
    assert [r.start for r in records[1:]] == [r.end for r in records[:-1]]
    assert len(queue) == 0


def test_clear_drops_what_has_not_run(queue):
    queue.push_action("smile")
    queue.push_action("stop")
    queue.clear()
    assert queue.run() == []


def test_an_unknown_program_is_refused(queue):
    with pytest.raises(UnknownMotorProgramError, match="'dance'"):
        queue.push_action("dance")
