"""Two frames of iCub's fingers closing around the object, for docs/robot.md.

    python docs/hand_frames.py            # writes docs/hand_open.png and docs/hand_closed.png

GRASP runs on the default scene (seed 0); a camera beside the object keeps two moments: the
open hand come down over the object, and the object held and lifted by the closed fingers.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from PIL import Image

from groundwork.files import write_bytes
from sim.embodiment import Embodiment
from sim.icub import ICub
from sim.queue import ActionQueue
from sim.recording import Camera
from sim.run import SETTLE_STEPS
from sim.scene import Scene
from sim.world import World

HERE = Path(__file__).parent


class Moments:
    """Keeps the frame with the open hand lowest over the object, and the last frame."""

    def __init__(self, camera: Camera) -> None:
        self.camera = camera
        self.lowest = np.inf
        self.open: np.ndarray | None = None
        self.last: np.ndarray | None = None

    def observe(self, world: World, body: Embodiment) -> None:
        if world.steps % 12:
            return
        assert isinstance(body, ICub)
        height = body.tool_pose()[0][2]
        if body.hand.at("open") and height < self.lowest:
            self.lowest = height
            self.open = self.camera.capture(world)
        self.last = self.camera.capture(world)


def main() -> None:
    scene = Scene()
    assert scene.object is not None
    centre = scene.arrange(0)["object"]
    start = centre[:2]
    world = World(scene, centre)
    body = ICub(world)
    for _ in range(SETTLE_STEPS):  # as a simulator does before its first episode
        body.apply()
        world.step()
    target = (start[0], start[1], scene.table.height + 0.05)
    camera = Camera(eye=(start[0] + 0.22, start[1] - 0.24, target[2] + 0.10), target=target)
    moments = Moments(camera)
    queue = ActionQueue(world, body, [moments])
    queue.push_action("grasp")
    (record,) = queue.run()
    body.close()
    world.close()
    print(f"grasp: {record.reason}")
    for name, image in (("hand_open.png", moments.open), ("hand_closed.png", moments.last)):
        assert image is not None
        buffer = io.BytesIO()
        Image.fromarray(image).save(buffer, format="PNG")
        print(f"wrote {write_bytes(HERE / name, buffer.getvalue())}")


if __name__ == "__main__":
    main()
