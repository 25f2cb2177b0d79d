"""A pinhole camera in the world: what it sees (colour) and which body each pixel shows
(PyBullet's segmentation mask), rendered by PyBullet's software renderer (no display needed)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from sim.world import World

Point = tuple[float, float, float]


@dataclass(frozen=True)
class Camera:
    """Looking from ``eye`` at ``target`` (world frame, metres), ``fov`` degrees vertically."""

    eye: Point
    target: Point
    width: int = 640
    height: int = 480
    fov: float = 45.0

    def render(self, world: World) -> tuple[np.ndarray, np.ndarray]:
        """An RGB image (height, width, 3) and the id of the body each pixel shows (-1: none)."""
        client = world.client
        view = client.computeViewMatrix(self.eye, self.target, (0, 0, 1))
        projection = client.computeProjectionMatrixFOV(
            self.fov, self.width / self.height, 0.05, 5.0
        )
        _, _, rgba, _, segmentation = client.getCameraImage(
            self.width, self.height, view, projection, renderer=client.ER_TINY_RENDERER
        )
        shape = (self.height, self.width)
        image = np.reshape(np.asarray(rgba, dtype=np.uint8), (*shape, 4))[..., :3]
        return image, np.reshape(np.asarray(segmentation, dtype=np.int64), shape)

    def capture(self, world: World) -> np.ndarray:
        """What the camera sees now, as an RGB image."""
        return self.render(world)[0]
