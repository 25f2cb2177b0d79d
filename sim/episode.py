"""What a run of a plan leaves: one record per action, with its checked outcome, and on request
the trajectory of the joints, the hand and the object. Plain data; no PyBullet here."""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from groundwork.files import write_text


@dataclass(frozen=True)
class ActionRecord:
    """One action of an episode: when it ran (simulated seconds) and whether its physical
    outcome was achieved, with the reason and what was measured to decide."""

    name: str
    start: float
    end: float
    achieved: bool
    reason: str
    ran: bool = True
    measured: Mapping[str, float] = field(default_factory=dict)

    def as_json(self) -> dict[str, object]:
        """The record as JSON data.

        >>> ActionRecord("stop", 0.0, 1.0, True, "held still").as_json()["achieved"]
        True
        """
        return {
            "name": self.name,
            "start": round(self.start, 6),
            "end": round(self.end, 6),
            "achieved": self.achieved,
            "reason": self.reason,
            "ran": self.ran,
            "measured": {key: round(value, 6) for key, value in self.measured.items()},
        }


@dataclass(frozen=True)
class Trajectory:
    """Samples of the robot's joints, its tool frame and the object, at ``times``."""

    times: np.ndarray
    joint_names: tuple[str, ...]
    joints: np.ndarray
    hand: np.ndarray
    object: np.ndarray | None

    def write_csv(self, path: Path) -> None:
        """One row per sample: time, each joint (rad or m), hand x y z, object x y z."""
        header = ["time", *self.joint_names, "hand_x", "hand_y", "hand_z"]
        columns = [self.times[:, None], self.joints, self.hand]
        if self.object is not None:
            header += ["object_x", "object_y", "object_z"]
            columns.append(self.object)
        rows = np.hstack(columns)
        text = io.StringIO(newline="")
        writer = csv.writer(text)
        writer.writerow(header)
        writer.writerows([f"{value:.6g}" for value in row] for row in rows)
        write_text(path, text.getvalue())


@dataclass(frozen=True)
class Episode:
    """A plan run on a robot: its actions in order, and the trajectory if it was recorded."""

    robot: str
    hand: str
    """How the robot held: iCub's ``fingers`` or ``magnet`` (a constraint), or ``gripper``."""
    seed: int | None
    object_start: tuple[float, float] | None
    actions: tuple[ActionRecord, ...]
    trajectory: Trajectory | None = None
    files: tuple[Path, ...] = ()
    """The frames and video written while it ran."""

    @property
    def achieved(self) -> bool:
        """Whether every action achieved its outcome."""
        return all(action.achieved for action in self.actions)

    @property
    def duration(self) -> float:
        """Simulated seconds from the first action's start to the last one's end."""
        return self.actions[-1].end - self.actions[0].start if self.actions else 0.0

    def as_json(self) -> dict[str, object]:
        """The episode as JSON data (the trajectory is written separately, as CSV)."""
        start = None if self.object_start is None else [round(v, 6) for v in self.object_start]
        return {
            "robot": self.robot,
            "hand": self.hand,
            "seed": self.seed,
            "object_start": start,
            "achieved": self.achieved,
            "actions": [action.as_json() for action in self.actions],
        }
