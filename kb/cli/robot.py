"""``kb run``: a word's primitives, run one after another on the simulated robot."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import click

from kb.cli.common import echo_json, format_option, load_base, paths_argument, word_argument
from kb.errors import UsageError
from kb.knowledge import KnowledgeBase

if TYPE_CHECKING:
    from sim import Episode


@dataclass(frozen=True)
class NetworkPlan:
    """What a trained network activates for a word, beside the word's symbolic expansion."""

    checkpoint: Path
    seed: int | None
    activations: dict[str, float]
    active: tuple[str, ...]
    expansion: tuple[str, ...]

    @property
    def missing(self) -> tuple[str, ...]:
        """Primitives of the expansion the network leaves inactive."""
        return tuple(p for p in dict.fromkeys(self.expansion) if p not in self.active)

    @property
    def extra(self) -> tuple[str, ...]:
        """Primitives the network activates that the expansion does not hold."""
        return tuple(p for p in self.active if p not in self.expansion)

    def differences(self) -> list[str]:
        """How the network's plan differs from the symbolic one, in words."""
        found = []
        if self.missing:
            found.append(f"the network leaves out {' '.join(self.missing)}")
        if self.extra:
            found.append(f"the network adds {' '.join(self.extra)}")
        if not found and self.active != self.expansion:
            found.append(
                "same primitives; the network gives them once each, in output order, "
                "not in the description's order"
            )
        return found

    def as_json(self) -> dict[str, object]:
        return {
            "checkpoint": str(self.checkpoint),
            "seed": self.seed,
            "activations": self.activations,
            "active": list(self.active),
            "expansion": list(self.expansion),
            "missing": list(self.missing),
            "extra": list(self.extra),
            "differences": self.differences(),
        }


def plan_words(
    base: KnowledgeBase, word: str, checkpoint: Path | None, network_seed: int | None
) -> tuple[tuple[str, ...], NetworkPlan | None]:
    """The primitive words the robot runs for ``word``, in order.

    Without a checkpoint, the word's symbolic expansion. With one, the primitives the trained
    network activates for the word (above ``net.ACTIVE_THRESHOLD``, in output-unit order), and
    how they compare with the expansion.
    """
    expansion = base.expand(word).sequence
    if checkpoint is None:
        return expansion, None
    import net

    network = net.load_checkpoint(checkpoint, base, network_seed)
    active = network.active_primitives(word)
    plan = NetworkPlan(
        checkpoint=checkpoint,
        seed=network.seed,
        activations=network.activate(word),
        active=active,
        expansion=expansion,
    )
    return active, plan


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
@word_argument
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
@click.option(
    "--checkpoint",
    type=click.Path(path_type=Path, file_okay=False),
    help="Run what this trained network outputs for WORD instead of its expansion.",
)
@click.option(
    "--network-seed",
    type=int,
    help="Which seed of the checkpoint, when it holds several (kb train --seeds N).",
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
    checkpoint: Path | None,
    network_seed: int | None,
    stop_on_failure: bool,
    self_collision: bool,
) -> None:
    """Run WORD's primitives on the simulated robot and check every physical outcome.

    WORD is expanded to its primitive words (kb expand WORD); each names a motor program,
    which runs on the robot seated at a table with one object on it. Prints one line per
    action with its outcome; exit 1 when any outcome was not achieved.

    With --checkpoint, the robot runs the primitives the trained network activates for WORD
    (once each, in output order) and the command says where they differ from the expansion;
    exit 1 also when the network activates none.
    """
    import sim

    if video is not None and video.suffix.lower() not in (".mp4", ".gif"):
        raise click.BadParameter("the video must be a .mp4 or .gif file", param_hint="--video")
    base = load_base(paths)
    words, network = plan_words(base, word, checkpoint, network_seed)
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
                **({"network": network.as_json()} if network else {}),
            }
        )
    else:
        if network:
            _print_network(word, network)
        _print_episode(word, words, episode, wall)
    grounded = network is None or bool(network.active)
    raise click.exceptions.Exit(0 if episode.achieved and grounded else 1)


def _print_network(word: str, network: NetworkPlan) -> None:
    shown = " ".join(f"{p}={a:.2f}" for p, a in network.activations.items())
    click.echo(f"network {network.checkpoint} (seed {network.seed}) for {word}: {shown}")
    click.echo(f"  active:    {' '.join(network.active) or '(none)'}")
    click.echo(f"  expansion: {' '.join(network.expansion)}")
    for difference in network.differences() or ["the network's plan is the expansion"]:
        click.echo(f"  {difference}")


def _print_episode(word: str, words: tuple[str, ...], episode: Episode, wall: float) -> None:
    where = ""
    if episode.object_start is not None:
        where = f", object at ({episode.object_start[0]:.3f}, {episode.object_start[1]:.3f})"
    click.echo(f"{word} on {episode.robot} (seed {episode.seed}{where}): {' '.join(words)}")
    width = max((len(primitive) for primitive in words), default=0)
    for action, primitive in zip(episode.actions, words, strict=True):
        mark = "ok  " if action.achieved else ("skip" if not action.ran else "FAIL")
        span = f"{action.start:6.2f}-{action.end:6.2f} s"
        click.echo(f"  {span}  {primitive:<{width}}  {mark}  {action.reason}")
    achieved = sum(action.achieved for action in episode.actions)
    click.echo(
        f"{achieved}/{len(episode.actions)} outcomes achieved;"
        f" {episode.duration:.2f} s simulated in {wall:.2f} s"
    )
