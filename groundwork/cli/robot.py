"""``kb run``: a word's primitives, run one after another on the simulated robot.

The workflow is :func:`groundwork.app.robot.run_word`; this module parses, calls, renders.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import click

from groundwork.cli.common import (
    echo_json,
    format_option,
    load_base,
    paths_argument,
    quiet_option,
    word_argument,
)
from groundwork.cli.options import SEED, NonEmptyPath
from sim.recording import DEFAULT_SIZE, VIEWS, parse_camera, parse_size
from sim.robots import ROBOTS

if TYPE_CHECKING:
    from groundwork.app.robot import NetworkPlan, RunResult
    from sim import ActionRecord

robot_option = click.option(
    "--robot",
    type=click.Choice(ROBOTS.names()),
    default="icub",
    show_default=True,
    help="The embodiment.",
)
scene_option = click.option(
    "--scene",
    "scene_path",
    type=NonEmptyPath(dir_okay=False),
    help="A scene YAML file (table, object, viewer).",
)


camera_option = click.option(
    "--camera",
    metavar="VIEW|EX,EY,EZ:TX,TY,TZ",
    help=f"What the recording sees: a view ({', '.join(VIEWS)}) or an eye:target pose (m).",
)
"""``--camera``, as kb run and kb decide take it."""

size_option = click.option(
    "--size",
    metavar="WxH",
    default=f"{DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}",
    show_default=True,
    help="Pixels of the recorded frames.",
)
"""``--size``, as kb run and kb decide take it."""


@click.command()
@word_argument
@paths_argument
@click.option(
    "--seed",
    type=SEED,
    default=0,
    show_default=True,
    help="Seed of the world (object's place).",
)
@robot_option
@format_option("text", "json")
@scene_option
@click.option(
    "--object",
    "object_name",
    metavar="NAME",
    help="Which of the scene's objects the word acts on (default: the first).",
)
@click.option("--gui", is_flag=True, help="Open PyBullet's window and run in real time.")
@camera_option
@size_option
@click.option(
    "--frames",
    type=NonEmptyPath(file_okay=False),
    help="Save what the camera sees as PNG frames in this (new or empty) directory.",
)
@click.option(
    "--video",
    type=NonEmptyPath(dir_okay=False),
    help="Save what the camera sees as a video (.mp4 or .gif).",
)
@click.option(
    "--trajectory",
    type=NonEmptyPath(dir_okay=False),
    help="Write the joint, hand and object trajectory to this CSV file.",
)
@click.option("--force", is_flag=True, help="Replace frames, video or trajectory that exist.")
@click.option(
    "--checkpoint",
    type=NonEmptyPath(file_okay=False),
    help="Run what this trained network generates for WORD instead of its expansion.",
)
@click.option(
    "--network-seed",
    type=SEED,
    help="Which seed of the checkpoint, when it holds several (kb train --seeds N).",
)
@click.option("--stop-on-failure", is_flag=True, help="Stop at the first outcome not achieved.")
@click.option("--self-collision", is_flag=True, help="Let the robot's links collide.")
@click.option(
    "--hand",
    type=click.Choice(["fingers", "magnet"]),
    help="How iCub holds: its fingers (contact and friction, the default) or a magnet (a"
    " constraint).",
)
@quiet_option
def run(
    word: str,
    paths: tuple[Path, ...],
    seed: int,
    robot: str,
    output_format: str,
    scene_path: Path | None,
    object_name: str | None,
    gui: bool,
    camera: str | None,
    size: str,
    frames: Path | None,
    video: Path | None,
    trajectory: Path | None,
    force: bool,
    checkpoint: Path | None,
    network_seed: int | None,
    stop_on_failure: bool,
    self_collision: bool,
    hand: str | None,
    quiet: bool,
) -> None:
    """Run WORD's primitives on the simulated robot and check every physical outcome.

    WORD is expanded to its primitive words (kb expand WORD); each names a motor program,
    which runs on the robot seated at a table with an object on it (with several, the one
    --object names; the others are judged too: a word that moves them fails). Prints one line
    per action, as it ends, with its outcome; exit 1 when any outcome was not achieved.

    With --checkpoint, the robot runs what the trained network generates for WORD and the
    command says where it differs from the expansion; the word is achieved only when that plan
    is the word's meaning as the network can say it (the expansion itself from a network of
    sequences, its primitives from the 2011 network of sets) and every outcome was achieved
    (exit 1 otherwise, "plan_exact" in JSON).
    """
    import sim
    from groundwork.app.decide import load_scene_file
    from groundwork.app.robot import check_outputs, plan_word, run_word

    check_outputs(frames, video, trajectory, force)
    chosen_camera = parse_camera(camera) if camera else None
    pixels = parse_size(size)
    base = load_base(paths)
    scene = load_scene_file(scene_path)[1] if scene_path else sim.Scene()
    try:
        scene.named(object_name)
    except sim.SceneError as error:
        raise sim.SceneError(str(error), str(scene_path) if scene_path else None) from None
    text = output_format == "text"
    plan = plan_word(base, word, checkpoint, network_seed)
    if text:
        if plan.network:
            _print_network(word, plan.network)
        where = sim.run.object_start(scene, seed, object_name)
        named = f" {object_name!r}" if object_name else ""
        at = f", object{named} at ({where[0]:.3f}, {where[1]:.3f})" if where else ""
        click.echo(f"{word} on {robot} (seed {seed}{at}): {' '.join(plan.primitives)}")
        if hand == "magnet":
            click.echo("  magnet hand: a touched object is fixed to the palm by a constraint")
    width = max((len(primitive) for primitive in plan.primitives), default=0)
    lines = iter(plan.primitives)

    def show(action: ActionRecord) -> None:
        line = _action_line(action, next(lines), width)
        if text:
            click.echo(line)
        elif not quiet and sys.stderr.isatty():
            click.echo(line, err=True)

    options = sim.RunOptions(
        robot=robot,
        seed=seed,
        scene=scene,
        object=object_name,
        gui=gui,
        stop_on_failure=stop_on_failure,
        camera=chosen_camera,
        size=pixels,
        frames=frames,
        video=video,
        force=force,
        self_collision=self_collision,
        hand=hand,
    )
    result = run_word(
        base,
        word,
        options,
        checkpoint=checkpoint,
        network_seed=network_seed,
        trajectory=trajectory,
        on_action=show,
    )
    if text:
        _print_summary(result)
    else:
        echo_json(result.as_json())
    raise click.exceptions.Exit(0 if result.achieved else 1)


def _action_line(action: ActionRecord, primitive: str, width: int) -> str:
    mark = "ok  " if action.achieved else ("skip" if not action.ran else "FAIL")
    span = f"{action.start:6.2f}-{action.end:6.2f} s"
    return f"  {span}  {primitive:<{width}}  {mark}  {action.reason}"


def _print_network(word: str, network: NetworkPlan) -> None:
    shown = " ".join(f"{p}={a:.2f}" for p, a in network.activations.items())
    click.echo(f"network {network.checkpoint} (seed {network.seed}) for {word}: {shown}")
    click.echo(f"  active:    {' '.join(network.active) or '(none)'}")
    click.echo(f"  expansion: {' '.join(network.expansion)}")
    for difference in network.differences() or ["the network's plan is the expansion"]:
        click.echo(f"  {difference}")


def _print_summary(result: RunResult) -> None:
    episode = result.episode
    achieved = sum(action.achieved for action in episode.actions)
    click.echo(
        f"{achieved}/{len(episode.actions)} outcomes achieved;"
        f" {episode.duration:.2f} s simulated in {result.wall_time:.2f} s"
    )
    if not result.plan_exact:
        click.echo(
            f"{result.plan.word} not achieved: the network's plan is not the word's expansion"
        )
    for line in written(result.files):
        click.echo(line)


def written(paths: Sequence[Path]) -> list[str]:
    """A ``wrote ...`` line per file written, the frames of one directory said in one line
    (``wrote 98 frames to DIR (frame_00000.png to frame_00097.png)``)."""
    items: list[Path] = []
    frames: dict[Path, list[Path]] = {}
    for path in paths:
        if path.name.startswith("frame_") and path.suffix == ".png":
            if path.parent not in frames:
                frames[path.parent] = []
                items.append(path.parent)
            frames[path.parent].append(path)
        else:
            items.append(path)
    return [
        f"wrote {len(frames[item])} frames to {item} ({frames[item][0].name} to"
        f" {frames[item][-1].name})"
        if item in frames
        else f"wrote {item}"
        for item in items
    ]
