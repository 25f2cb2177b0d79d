"""A face made visible: mouth and brow markers on a robot link, one set per expression.

iCub shows its emotions with LEDs behind the face cover (mouth and eyebrows, driven by its
emotion interface: ``hap``, ``sad``, ``neu``, ...). The full-body URDFs have no LEDs, so each
expression here is a small visual-only body (no collision, no mass) of red bars; the shown one
sits on the face, the others are hidden away below the floor.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from sim.camera import Camera
from sim.physics import import_pybullet

if TYPE_CHECKING:
    from sim.world import World

EXPRESSIONS: dict[str, str] = {"smile": "hap", "frown": "sad", "neutral": "neu"}
"""Motor program name -> iCub emotion code."""

LED_COLOUR = (0.95, 0.05, 0.05, 1.0)
HIDDEN = (0.0, 0.0, -5.0)
VIEWER_IMAGE = (320, 240)
"""Pixels of the image in which the viewer's eye looks for the face."""
VIEWER_FOV = 20.0
"""Degrees (vertically) of the viewer's eye, centred on the face."""

# Bars of each expression in the face frame (x out of the face, y to the robot's left, z up):
# (centre y, centre z, tilt about x in rad). Mouth bars at z < 0, brows above.
_MOUTH = {
    "hap": [(-0.016, 0.004, -0.6), (0.0, -0.002, 0.0), (0.016, 0.004, 0.6)],
    "sad": [(-0.016, -0.004, 0.6), (0.0, 0.002, 0.0), (0.016, -0.004, -0.6)],
    "neu": [(-0.014, 0.0, 0.0), (0.0, 0.0, 0.0), (0.014, 0.0, 0.0)],
}
_BROWS = {
    "hap": [(-0.022, 0.052, -0.25), (0.022, 0.052, 0.25)],
    "sad": [(-0.022, 0.046, 0.35), (0.022, 0.046, -0.35)],
    "neu": [(-0.022, 0.048, 0.0), (0.022, 0.048, 0.0)],
}
_BAR_HALF = (0.002, 0.008, 0.0018)


class Face:
    """Expression markers that follow link ``link`` of ``body`` (-1: its base).

    ``offset`` places the face frame in the link's frame (position, quaternion); ``scale``
    sizes the bars (1 for iCub's head).
    """

    def __init__(
        self,
        client: Any,
        body: int,
        link: int,
        offset: tuple[tuple[float, ...], tuple[float, ...]],
        scale: float = 1.0,
    ) -> None:
        pybullet = import_pybullet()
        self.client = client
        self.body = body
        self.link = link
        self.offset = offset
        self.expression = "neu"
        self.markers: dict[str, int] = {}
        for code in EXPRESSIONS.values():
            bars = _MOUTH[code] + _BROWS[code]
            shape = client.createVisualShapeArray(
                shapeTypes=[pybullet.GEOM_BOX] * len(bars),
                halfExtents=[[h * scale for h in _BAR_HALF]] * len(bars),
                rgbaColors=[LED_COLOUR] * len(bars),
                visualFramePositions=[(0.0, y * scale, z * scale) for y, z, _ in bars],
                visualFrameOrientations=[
                    client.getQuaternionFromEuler((tilt, 0.0, 0.0)) for _, _, tilt in bars
                ],
            )
            self.markers[code] = client.createMultiBody(
                baseMass=0, baseVisualShapeIndex=shape, basePosition=HIDDEN
            )
        self.follow()

    def place(self) -> tuple[np.ndarray, np.ndarray]:
        """Where the face frame is now (position, quaternion), following the link."""
        if self.link < 0:
            position, orientation = self.client.getBasePositionAndOrientation(self.body)
        else:
            state = self.client.getLinkState(self.body, self.link, computeForwardKinematics=True)
            position, orientation = state[4], state[5]
        placed = self.client.multiplyTransforms(position, orientation, *self.offset)
        return np.array(placed[0]), np.array(placed[1])

    def show(self, program: str) -> None:
        """Show the expression of motor program ``program`` (smile, frown or neutral)."""
        self.expression = EXPRESSIONS[program]
        self.follow()

    def reset(self) -> None:
        """Back to the neutral expression, as at the start."""
        self.expression = "neu"
        self.follow()

    def follow(self) -> None:
        """Put the shown marker on the face where the link is now, the others out of sight."""
        position, orientation = self.place()
        for code, marker in self.markers.items():
            if code == self.expression:
                self.client.resetBasePositionAndOrientation(marker, position, orientation)
            else:
                self.client.resetBasePositionAndOrientation(marker, HIDDEN, (0, 0, 0, 1))

    def seen_from(self, world: World, eye: tuple[float, float, float]) -> dict[str, int]:
        """How many pixels of each expression's marker an eye at ``eye`` sees, looking at the
        face: the segmentation mask of PyBullet's renderer, so whatever stands between (the
        head itself when the face is turned away, the arm) hides the face."""
        self.follow()
        position, _ = self.place()
        camera = Camera(eye, tuple(position), *VIEWER_IMAGE, fov=VIEWER_FOV)
        _, segmentation = camera.render(world)
        bodies = segmentation & ((1 << 24) - 1)
        return {code: int((bodies == marker).sum()) for code, marker in self.markers.items()}
