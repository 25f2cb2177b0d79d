"""What a camera sees, and what a run records: frames (PNG), a video (MP4 or GIF), the
joint trajectory. Each is an observer of the action queue, called after every physics step.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sim.embodiment import Embodiment
from sim.episode import Trajectory
from sim.errors import MissingPackageError
from sim.physics import TIMESTEP
from sim.world import World

VIDEO_SUFFIXES = (".mp4", ".gif")


@dataclass(frozen=True)
class Camera:
    """A pinhole camera looking from ``eye`` at ``target`` (world frame, metres)."""

    eye: tuple[float, float, float] = (0.95, -0.75, 1.05)
    target: tuple[float, float, float] = (0.22, -0.08, 0.65)
    width: int = 480
    height: int = 360
    fov: float = 45.0
    fps: float = 10.0

    def capture(self, world: World) -> np.ndarray:
        """An RGB image (height, width, 3) of the world now (PyBullet's software renderer)."""
        client = world.client
        view = client.computeViewMatrix(self.eye, self.target, (0, 0, 1))
        projection = client.computeProjectionMatrixFOV(
            self.fov, self.width / self.height, 0.05, 5.0
        )
        _, _, rgba, _, _ = client.getCameraImage(
            self.width, self.height, view, projection, renderer=client.ER_TINY_RENDERER
        )
        return np.reshape(np.asarray(rgba, dtype=np.uint8), (self.height, self.width, 4))[..., :3]


class FrameRecorder:
    """Saves what ``camera`` sees, ``camera.fps`` times per simulated second: numbered PNGs
    into ``frames`` and/or a video into ``video`` (``.mp4`` through imageio's ffmpeg, ``.gif``
    through Pillow). Call :meth:`close` at the end to finish the video."""

    def __init__(
        self, camera: Camera, frames: Path | None = None, video: Path | None = None
    ) -> None:
        self.camera = camera
        self.frames = frames
        self.video = video
        self.every = max(1, round(1.0 / (camera.fps * TIMESTEP)))
        self.count = 0
        self._gif: list[Any] = []
        self._writer: Any = None
        if frames is not None:
            frames.mkdir(parents=True, exist_ok=True)
        if video is not None and video.suffix.lower() == ".mp4":
            try:
                import imageio.v2 as imageio
            except ImportError:
                raise MissingPackageError("imageio[ffmpeg]", "an MP4 video") from None
            video.parent.mkdir(parents=True, exist_ok=True)
            self._writer = imageio.get_writer(
                video, fps=camera.fps, macro_block_size=8, ffmpeg_log_level="error"
            )

    def observe(self, world: World, body: Embodiment) -> None:
        """Capture a frame when one is due."""
        if world.steps % self.every:
            return
        body.face.follow()
        image = self.camera.capture(world)
        from PIL import Image

        if self.frames is not None:
            Image.fromarray(image).save(self.frames / f"frame_{self.count:05d}.png")
        if self._writer is not None:
            self._writer.append_data(image)
        elif self.video is not None:
            self._gif.append(Image.fromarray(image))
        self.count += 1

    def close(self) -> None:
        """Finish the video file, if one is being written."""
        if self._writer is not None:
            self._writer.close()
        elif self.video is not None and self._gif:
            self.video.parent.mkdir(parents=True, exist_ok=True)
            duration = round(1000 / self.camera.fps)
            self._gif[0].save(
                self.video, save_all=True, append_images=self._gif[1:], duration=duration, loop=0
            )


class TrajectoryRecorder:
    """Samples joints, tool frame and object every ``every`` physics steps."""

    def __init__(self, every: int = 8) -> None:
        self.every = every
        self.rows: list[tuple[float, np.ndarray, np.ndarray, np.ndarray | None]] = []
        self.names: tuple[str, ...] = ()

    def observe(self, world: World, body: Embodiment) -> None:
        """Record a sample when one is due."""
        if world.steps % self.every:
            return
        self.names = tuple(body.names)
        where = world.object_position() if world.object is not None else None
        self.rows.append((world.time, body.joint_positions(), body.tool_pose()[0], where))

    def trajectory(self) -> Trajectory:
        """What was recorded."""
        has_object = bool(self.rows) and self.rows[0][3] is not None
        return Trajectory(
            times=np.array([row[0] for row in self.rows]),
            joint_names=self.names,
            joints=np.array([row[1] for row in self.rows]).reshape(len(self.rows), -1),
            hand=np.array([row[2] for row in self.rows]).reshape(len(self.rows), 3),
            object=np.array([row[3] for row in self.rows]) if has_object else None,
        )


class RealTime:
    """Slows the simulation to real time, for watching in PyBullet's window."""

    def __init__(self) -> None:
        self.started = time.perf_counter()

    def observe(self, world: World, body: Embodiment) -> None:
        """Sleep until the wall clock catches up with simulated time."""
        body.face.follow()
        ahead = world.time - (time.perf_counter() - self.started)
        if ahead > 0:
            time.sleep(ahead)
