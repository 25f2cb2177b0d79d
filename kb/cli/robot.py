"""``kb run``: a word's primitives, run one after another on the simulated robot."""

from __future__ import annotations

import time
from pathlib import Path
from typing import TYPE_CHECKING

import click

from kb.cli.common import echo_json, format_option, load_base, paths_argument
from kb.errors import UsageError
from kb.knowledge import KnowledgeBase

if TYPE_CHECKING:
    from sim import Episode


def plan_words(base: KnowledgeBase, word: str) -> tuple[str, ...]:
    """The primitive words the robot runs for ``word``, in order: its symbolic expansion."""
    return base.expand(word).sequence


def motor_plan(base: KnowledgeBase, words: tuple[str, ...]) -> list[str]:
    """The motor program each primitive word names."""
    plan = []
    for primitive in words:
        motor = base[primitive].motor
        if motor is None:
            raise UsageError(f"primitive {primitive} names no motor program")
        plan.append(motor)
    return plan


@click.command()
@click.argument("word")
@paths_argument
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the object's place.")
@click.option(
    "--robot",
    type=click.Choice(["icub", "panda"]),
    default="icub",
    show_default=True,
    help="The embodiment.",
)
@format_option("text", "json")
@click.option(
    "--scene",
    "scene_path",
    type=click.Path(path_type=Path, dir_okay=False),
    help="A scene YAML file (table, object).",
)
@click.option("--gui", is_flag=True, help="Open PyBullet's window and run in real time.")
@click.option(
    "--frames",
    type=click.Path(path_type=Path, file_okay=False),
    help="Save what the camera sees as PNG frames in this directory.",
)
@click.option(
    "--video",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Save what the camera sees as a video (.mp4 or .gif).",
)
@click.option(
    "--trajectory",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Write the joint, hand and object trajectory to this CSV file.",
)
@click.option("--stop-on-failure", is_flag=True, help="Stop at the first outcome not achieved.")
@click.option("--self-collision", is_flag=True, help="Let the robot's links collide.")
def run(
    word: str,
    paths: tuple[Path, ...],
    seed: int,
    robot: str,
    output_format: str,
    scene_path: Path | None,
    gui: bool,
    frames: Path | None,
    video: Path | None,
    trajectory: Path | None,
    stop_on_failure: bool,
    self_collision: bool,
) -> None:
    """Run WORD's primitives on the simulated robot and check every physical outcome.

    WORD is expanded to its primitive words (kb expand WORD); each names a motor program,
    which runs on the robot seated at a table with one object on it. Prints one line per
    action with its outcome; exit 1 when any outcome was not achieved.
    """
    import sim

    if video is not None and video.suffix.lower() not in (".mp4", ".gif"):
        raise click.BadParameter("the video must be a .mp4 or .gif file", param_hint="--video")
    base = load_base(paths)
    words = plan_words(base, word)
    plan = motor_plan(base, words)
    scene = sim.load_scene(scene_path) if scene_path else sim.Scene()
    started = time.perf_counter()
    episode = sim.simulate(
        plan,
        robot=robot,
        seed=seed,
        scene=scene,
        gui=gui,
        stop_on_failure=stop_on_failure,
        frames=frames,
        video=video,
        trajectory=trajectory is not None,
        self_collision=self_collision,
    )
    wall = time.perf_counter() - started
    if trajectory is not None and episode.trajectory is not None:
        episode.trajectory.write_csv(trajectory)
    if output_format == "json":
        actions = [
            {"word": primitive, **action.as_json()}
            for action, primitive in zip(episode.actions, words, strict=True)
        ]
        echo_json(
            {
                "word": word,
                "plan": list(words),
                **episode.as_json(),
                "actions": actions,
                "wall_time": round(wall, 3),
            }
        )
    else:
        _print_episode(word, words, episode, wall)
    raise click.exceptions.Exit(0 if episode.achieved else 1)


def _print_episode(word: str, words: tuple[str, ...], episode: Episode, wall: float) -> None:
    where = ""
    if episode.object_start is not None:
        where = f", object at ({episode.object_start[0]:.3f}, {episode.object_start[1]:.3f})"
    click.echo(f"{word} on {episode.robot} (seed {episode.seed}{where}): {' '.join(words)}")
    width = max(len(primitive) for primitive in words)
    for action, primitive in zip(episode.actions, words, strict=True):
        mark = "ok  " if action.achieved else ("skip" if not action.ran else "FAIL")
        span = f"{action.start:6.2f}-{action.end:6.2f} s"
        click.echo(f"  {span}  {primitive:<{width}}  {mark}  {action.reason}")
    achieved = sum(action.achieved for action in episode.actions)
    click.echo(
        f"{achieved}/{len(episode.actions)} outcomes achieved;"
        f" {episode.duration:.2f} s simulated in {wall:.2f} s"
    )
