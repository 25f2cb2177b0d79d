"""``kb decide``: the robot perceives an object, judges it and runs ACCEPT or REJECT."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import click

from groundwork.cli.common import echo_json, format_option, paths_argument, quiet_option
from groundwork.cli.options import FRACTION, SEED, NonEmptyPath
from groundwork.cli.robot import camera_option, robot_option, size_option, written

if TYPE_CHECKING:
    from groundwork.app.decide import Decision


@click.command()
@paths_argument
@click.option(
    "--object",
    "object_name",
    metavar="NAME",
    help="A catalogue object to show; with --scene, which of the scene's objects (default: its"
    " first).",
)
@click.option(
    "--objects",
    type=NonEmptyPath(dir_okay=False),
    help="The object catalogue (default: the shipped lexicon/objects.yaml).",
)
@click.option(
    "--scene",
    "scene_path",
    type=NonEmptyPath(dir_okay=False),
    help="A scene file whose object is given inline or names a catalogue object.",
)
@click.option(
    "--checkpoint",
    type=NonEmptyPath(file_okay=False),
    help="A run of kb train --objects: its perceptual pathway judges, its word network "
    "expands the chosen word.",
)
@click.option("--network-seed", type=SEED, help="Which seed of the networks (default: the first).")
@click.option(
    "--threshold",
    type=FRACTION,
    default=0.5,
    show_default=True,
    help="ACCEPT when the predicted likeness is at least this.",
)
@click.option("--accept", "accept_word", metavar="WORD", help="The word run to accept.")
@click.option("--reject", "reject_word", metavar="WORD", help="The word run to reject.")
@robot_option
@click.option("--seed", type=SEED, default=0, show_default=True, help="Seed of the object's place.")
@format_option("text", "json")
@click.option(
    "--frames",
    type=NonEmptyPath(file_okay=False),
    help="Save what the camera sees as PNG frames: DIR/perceive/ and DIR/<word>/.",
)
@click.option(
    "--video",
    type=NonEmptyPath(dir_okay=False),
    help="Save the chosen word's episode as a video (.mp4 or .gif); PERCEIVE's goes "
    "beside it as STEM-perceive.SUFFIX.",
)
@camera_option
@size_option
@click.option(
    "--hand",
    type=click.Choice(["fingers", "magnet"]),
    help="How iCub holds (to lift and weigh the object, and for the word): its fingers (the"
    " default) or a magnet (a constraint).",
)
@click.option("--force", is_flag=True, help="Replace frames and videos that exist.")
@quiet_option
def decide(
    paths: tuple[Path, ...],
    object_name: str | None,
    objects: Path | None,
    scene_path: Path | None,
    checkpoint: Path | None,
    network_seed: int | None,
    threshold: float,
    accept_word: str | None,
    reject_word: str | None,
    robot: str,
    seed: int,
    output_format: str,
    frames: Path | None,
    video: Path | None,
    camera: str | None,
    size: str,
    hand: str | None,
    force: bool,
    quiet: bool,
) -> None:
    """Show the robot an object: it perceives it, judges it, and runs ACCEPT or REJECT.

    The robot measures the object itself (PERCEIVE: colour, size and shape with its camera,
    mass by lifting it); the perceptual pathway predicts how much it is liked; at or above
    --threshold the robot runs ACCEPT, else REJECT (or the words of --accept/--reject, or of
    the catalogue's decisions:). Without --checkpoint the pathway is first trained on the
    catalogue (seeded, a second or so). Each stage is announced on standard error as it
    begins (unless -q). Exit 0 when the decision was made and the chosen word achieved (every
    outcome, and with --checkpoint a plan that is the word's expansion), 1 otherwise.
    """
    import sim
    from groundwork.app.decide import decide as run_decision
    from sim.recording import parse_camera, parse_size

    if object_name is None and scene_path is None:
        raise click.UsageError("give --object NAME or --scene FILE (or both: NAME in FILE)")
    if video is not None and video.suffix.lower() not in (".mp4", ".gif"):
        raise click.BadParameter("the video must be a .mp4 or .gif file", param_hint="--video")
    if (accept_word is None) != (reject_word is None):
        raise click.UsageError("--accept and --reject go together")

    def stage(message: str) -> None:
        if not quiet:
            click.echo(f"kb: {message}", err=True)

    options = sim.RunOptions(
        robot=robot,
        seed=seed,
        camera=parse_camera(camera) if camera else None,
        size=parse_size(size),
        frames=frames,
        video=video,
        force=force,
        hand=hand,
    )

    result = run_decision(
        paths,
        object_name=object_name,
        objects=objects,
        scene_path=scene_path,
        checkpoint=checkpoint,
        network_seed=network_seed,
        threshold=threshold,
        decisions=(accept_word, reject_word) if accept_word and reject_word else None,
        options=options,
        on_stage=stage,
    )
    if result.trained is not None and not quiet:
        run = result.trained
        accuracy = run.held_out_accuracy[0]
        click.echo(
            f"kb: trained on {len(run.catalogue.training)} objects of {run.catalogue.name}"
            f" (seed {result.network_seed}): this network decides {accuracy:.0%} of the"
            f" {len(run.catalogue.testing)} held-out objects as their labels do, from their true"
            " features (not from what the robot perceives)",
            err=True,
        )
    if output_format == "json":
        echo_json(as_json(result))
    else:
        _print(result)
    raise click.exceptions.Exit(0 if result.achieved else 1)


def as_json(result: Decision) -> dict[str, object]:
    """The decision as JSON: ``perceived``, ``true``, ``likeness``, ``decision``, ``episode``."""
    features = result.perception.features
    return {
        "object": result.object,
        "perceived": features.as_json() if features else None,
        "true": result.true.as_json(),
        "likeness": None if result.likeness is None else round(result.likeness, 6),
        "threshold": result.threshold,
        "decision": result.decision,
        "episode": result.run.as_json() if result.run else None,
        "placed_back": result.placed_back,
        "perception": {
            "achieved": features is not None,
            "reason": result.perception.failure or result.perception.episode.actions[0].reason,
            "episode": result.perception.episode.as_json(),
        },
        "network_seed": result.network_seed,
        "pathway": result.trained.as_json() if result.trained else "checkpoint",
    }


def _print(result: Decision) -> None:
    perception = result.perception
    robot = perception.episode.robot
    name = f" {result.object}" if result.object else ""
    click.echo(f"the robot ({robot}, seed {perception.episode.seed}) perceives the object{name}")
    if perception.features is None:
        click.echo(f"  perception failed: {perception.failure}")
        click.echo("no decision: the robot could not measure the object")
        return
    click.echo(f"  perceived: {perception.features.describe()}")
    click.echo(f"  true:      {result.true.describe()}")
    assert result.likeness is not None and result.run is not None
    plan, episode = result.run.plan.primitives, result.run.episode
    side = ">=" if result.likeness >= result.threshold else "<"
    click.echo(
        f"likeness {result.likeness:.2f} {side} threshold {result.threshold:.2f}: {result.decision}"
    )
    if result.placed_back:
        click.echo(f"  ({result.placed_back})")
    click.echo(f"{result.decision}: {' '.join(plan)} (continuing the world PERCEIVE left)")
    width = max((len(word) for word in plan), default=0)
    for action, word in zip(episode.actions, plan, strict=True):
        mark = "ok  " if action.achieved else ("skip" if not action.ran else "FAIL")
        span = f"{action.start:6.2f}-{action.end:6.2f} s"
        click.echo(f"  {span}  {word:<{width}}  {mark}  {action.reason}")
    achieved = sum(action.achieved for action in episode.actions)
    click.echo(f"{achieved}/{len(episode.actions)} outcomes achieved")
    if not result.run.plan_exact:
        why = "the network's plan is not the word's expansion"
        click.echo(f"{result.decision} not achieved: {why}")
    for line in written((*result.perception.episode.files, *result.run.files)):
        click.echo(line)


def perception_text(data: dict) -> str:
    """The perceptual pathway's lines of ``kb train --objects`` (from its summary)."""
    accuracy, rmse = data["held_out_accuracy"], data["held_out_rmse"]
    return (
        f"perceptual pathway on {data['catalogue']} ({data['training_objects']} objects trained,"
        f" {data['held_out_objects']} held out, {len(data['seeds'])} seeds):\n"
        f"  held-out decision accuracy {accuracy['mean']:.1%} +- {accuracy['sd']:.1%}\n"
        f"  held-out likeness RMSE     {rmse['mean']:.3f} +- {rmse['sd']:.3f}"
    )
