"""``kb train``, ``kb activate`` and ``kb replicate``: the grounding network.

This module is imported only when one of these commands runs, so it may import torch (through
``net``) at the top.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Literal, TypeVar, get_args, get_origin

import click
from tqdm import tqdm

import kb
import net
import net.checkpoint
from groundwork import files
from groundwork.app.decide import train_perception
from groundwork.errors import GroundworkError
from kb.cli.common import (
    echo_json,
    format_option,
    load_base,
    paths_argument,
    quiet_option,
    word_argument,
)
from kb.cli.decide import perception_text
from kb.knowledge import KnowledgeBase
from kb.objects import load_catalogue
from net import report
from net.config import Presentation
from net.curriculum import Progress
from net.figures import write_figures
from net.readings import Reading, describe
from net.stuck import train_restarting
from net.summary import summarise

F = TypeVar("F", bound=Callable[..., Any])

PAPER_FIGURES = {"BG": "fig3-BG.png", "HG1": "fig5-HG1.png", "HG2": "fig6-HG2.png"}
"""The paper's figure numbers for the RMSE of each stage."""


def config_options(command: F) -> F:
    """A ``--option`` for every field of ``TrainingConfig``; given ones override ``--config``."""
    for name, field in reversed(net.TrainingConfig.model_fields.items()):
        flag = name.replace("_", "-")
        text = f"{field.description} [default: {field.default}]"
        if field.annotation is bool:
            option = click.option(f"--{flag}/--no-{flag}", name, default=None, help=text)
        elif get_origin(field.annotation) is Literal:
            choices = click.Choice(get_args(field.annotation))
            option = click.option(f"--{flag}", name, type=choices, default=None, help=text)
        else:
            option = click.option(f"--{flag}", name, type=field.annotation, default=None, help=text)
        command = option(command)
    return command


def _overrides(settings: dict[str, Any]) -> dict[str, Any]:
    return {name: value for name, value in settings.items() if value is not None}


def seeds_option(default: int) -> Callable[[F], F]:
    return click.option(
        "--seeds",
        "n_seeds",
        type=click.IntRange(min=1),
        default=default,
        show_default=True,
        help="How many seeds (networks) to train.",
    )


first_seed_option = click.option(
    "--first-seed",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Seeds are FIRST, FIRST+1, …",
)
force_option = click.option(
    "--force", is_flag=True, help="Overwrite a checkpoint already in the output directory."
)


@click.command()
@paths_argument
@seeds_option(1)
@first_seed_option
@click.option(
    "--config",
    "config_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="A YAML file of training settings (see docs/network.md).",
)
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    help="Where to write checkpoints, summary.json and figures, whole [default: "
    "runs/train-<lexicon name>, the name made a safe file name].",
)
@force_option
@format_option("text", "json")
@quiet_option
@click.option(
    "--objects",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Also train the perceptual pathway on this object catalogue (kb decide uses it).",
)
@config_options
def train(
    paths: tuple[Path, ...],
    n_seeds: int,
    first_seed: int,
    config_file: Path | None,
    out: Path | None,
    force: bool,
    output_format: str,
    quiet: bool,
    objects: Path | None,
    **settings: Any,
) -> None:
    """Train the grounding network on a lexicon, level by level, once per seed.

    Prints each stage's RMSE over seeds, retention and fidelity; writes a checkpoint per seed
    (seed-K.safetensors and seed-K.json), summary.json and the RMSE figures to --out.
    """
    base = load_base(paths)
    catalogue = load_catalogue(objects) if objects is not None else None
    config = net.load_config(config_file, _overrides(settings))
    out = out or Path("runs") / f"train-{files.slug(base.lexicon.name, 'lexicon')}"
    seeds = range(first_seed, first_seed + n_seeds)
    with files.run_directory(out, force=force, kind="training run") as staging:
        with _progress(len(base.levels) * config.iterations, len(seeds), quiet) as progress:
            started = time.perf_counter()
            run = net.train(base, config, seeds, progress)
            seconds = time.perf_counter() - started
        summary = {**summarise(run), "seconds": round(seconds, 3)}
        net.write_checkpoint(run, staging)
        if catalogue is not None:
            perception = train_perception(catalogue, seeds)
            perception.save(staging)
            summary["perception"] = perception.as_json()
        write_figures(run, staging)
        files.write_json(staging / "summary.json", summary)
    if output_format == "json":
        echo_json(summary)
        return
    click.echo(f"# {base.lexicon.name}: {len(seeds)} seeds, {seconds:.1f} s\n")
    click.echo(report.run_text(summary) + "\n")
    if catalogue is not None:
        click.echo(perception_text(summary["perception"]) + "\n")
    click.echo(f"wrote {len(seeds)} checkpoints, summary.json and figures to {out}")


@click.command()
@word_argument
@paths_argument
@click.option(
    "--checkpoint",
    type=click.Path(path_type=Path),
    required=True,
    help="A directory written by kb train.",
)
@click.option(
    "--seed",
    type=click.IntRange(min=0),
    help="Which seed, when the checkpoint holds several.",
)
@format_option("text", "json")
def activate(
    word: str, paths: tuple[Path, ...], checkpoint: Path, seed: int | None, output_format: str
) -> None:
    """The network's output for WORD: every primitive's activation, the ones above threshold,
    and the primitives of WORD's symbolic expansion beside them."""
    base = load_base(paths)
    base[word]  # an unknown word fails here, with a suggestion
    model = net.load_checkpoint(checkpoint, base, seed)
    activations = model.activate(word)
    active = model.active_primitives(word)
    expansion = base.expand(word)
    exact = set(active) == set(expansion.primitives)
    if output_format == "json":
        echo_json(
            {
                "word": word,
                "level": kb.level_name(base.level_of(word)),
                "seed": model.seed,
                "threshold": model.config.threshold,
                "activations": activations,
                "active": list(active),
                "expansion": list(expansion.primitives),
                "sequence": list(expansion.sequence),
                "grounded_exactly": exact,
            }
        )
        return
    click.echo(f"{word} ({kb.level_name(base.level_of(word))}), seed {model.seed}")
    width = max(map(len, activations))
    for name, value in activations.items():
        bar = "█" * round(20 * value)
        mark = "  active" if value > model.config.threshold else ""
        click.echo(f"  {name:<{width}}  {value:.4f}  {bar:<20}{mark}")
    click.echo(f"active:    {' '.join(active) or '(none)'}")
    click.echo(f"expansion: {' '.join(expansion.primitives)}")
    click.echo("grounded exactly" if exact else "NOT grounded exactly")


@click.command()
@paths_argument
@seeds_option(1000)
@first_seed_option
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    help="Where to write figures, tables and checkpoints [default: runs/replication; with "
    "--readings, runs/readings].",
)
@click.option(
    "--presentation",
    type=click.Choice(get_args(Presentation)),
    default=net.TrainingConfig().presentation,
    show_default=True,
    help="Order of the patterns (the paper does not say).",
)
@click.option(
    "--readings",
    "grid_file",
    is_flag=False,
    flag_value="default",
    default=None,
    metavar="[FILE]",
    help="Judge a grid of readings of the paper by its three claims instead: the default grid "
    "(docs/network.md), or a YAML file mapping reading names to settings.",
)
@click.option(
    "--restart-stuck",
    "restarts",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Train a stuck seed again from new random streams, up to this many times; every "
    "restart is counted in the report.",
)
@force_option
@format_option("text", "json")
@quiet_option
def replicate(
    paths: tuple[Path, ...],
    n_seeds: int,
    first_seed: int,
    out: Path | None,
    presentation: str,
    grid_file: str | None,
    restarts: int,
    force: bool,
    output_format: str,
    quiet: bool,
) -> None:
    """The paper's experiment: its lexicon (or PATH) and parameters, over many seeds.

    Prints Table I beside the paper's (median, IQR, stuck seeds, mean ± sd), the stuck seeds
    of each stage (word and unit that failed), the paper's claim (RMSE below 0.02 after 5,000
    iterations of each stage), retention and fidelity, without and with rehearsal. Writes
    Figs. 3, 5 and 6, the retention figures, replication.json and replication.md, and
    checkpoints under no-rehearsal/ and rehearsal/.

    With --readings, trains each reading of a grid instead and prints, per reading, the share
    of seeds each of the paper's three claims holds for, beside Table I; writes readings.json
    and readings.md.
    """
    base = load_base(paths)
    seeds = range(first_seed, first_seed + n_seeds)
    if grid_file is not None:
        out = out or Path("runs/readings")
        files.check_writable(out, directory=True)
        _replicate_readings(base, grid_file, seeds, restarts, out, force, output_format, quiet)
        return
    out = out or Path("runs/replication")
    setups = {
        "no-rehearsal": net.TrainingConfig(presentation=presentation),
        "rehearsal": net.TrainingConfig(presentation=presentation, rehearse=True),
    }
    settings = {
        "lexicon": base.content_hash,
        "seeds": list(seeds),
        "configs": {setup: config.model_dump(mode="json") for setup, config in setups.items()},
        "checkpoint_version": net.checkpoint.VERSION,
        "restart_budget": restarts,
    }
    summaries = None if force else _replication_made_with(out, settings)
    kept = summaries is not None
    if summaries is None:
        summaries = _replicate(base, setups, seeds, restarts, settings, out, force, quiet)
    if output_format == "json":
        echo_json(summaries)
        return
    click.echo(_replication_text(base, summaries))
    if kept:
        click.echo(
            f"\nkept {out}: it holds this replication already (same lexicon, seeds and "
            "settings); pass --force to train it again"
        )
    else:
        click.echo(f"\nwrote figures, replication.md, replication.json and checkpoints to {out}")


def _replicate(
    base: KnowledgeBase,
    setups: dict[str, net.TrainingConfig],
    seeds: range,
    restarts: int,
    settings: dict[str, Any],
    out: Path,
    force: bool,
    quiet: bool,
) -> dict[str, Any]:
    """Train every setup and write the replication to ``out`` whole; its summaries.

    ``out`` is written as one run directory (refused at once if another process is writing
    it), each setup's checkpoint in it as a run directory of its own, ``settings.json`` last
    but the manifest, so a later run can tell whether ``out`` is the replication it asks for.
    """
    summaries = {}
    with files.run_directory(out, force=force, kind="replication") as staging:
        for setup, config in setups.items():
            total = len(base.levels) * config.iterations
            with _progress(total, len(seeds), quiet, setup) as progress:
                started = time.perf_counter()
                restarted = train_restarting(base, config, seeds, restarts, progress)
                seconds = time.perf_counter() - started
            run = restarted.run
            summaries[setup] = {
                **summarise(run),
                "reading": describe(config),
                "restarts": restarted.as_dict(),
                "seconds": round(seconds, 3),
            }
            with files.run_directory(staging / setup, kind="checkpoint") as checkpoint:
                net.write_checkpoint(run, checkpoint)
                files.write_json(checkpoint / "summary.json", summaries[setup])
                if setup != "no-rehearsal":
                    write_figures(run, checkpoint)
            if setup == "no-rehearsal":
                write_figures(run, staging, PAPER_FIGURES)
        files.write_text(staging / "replication.md", _replication_text(base, summaries) + "\n")
        files.write_json(staging / "replication.json", summaries)
        files.write_json(staging / _SETTINGS, settings)
    return summaries


_SETTINGS = "settings.json"
"""What a replication was made with: the lexicon's hash, the seeds, the configs."""


def _replication_made_with(out: Path, settings: dict[str, Any]) -> dict[str, Any] | None:
    """The summaries of the complete replication in ``out``, if it was made with ``settings``."""
    if not (out / files.MANIFEST).is_file():
        return None
    try:
        files.check_complete(out, kind="replication", verify=[_SETTINGS, "replication.json"])
        made_with = json.loads(files.read_text(out / _SETTINGS))
        summaries = json.loads(files.read_text(out / "replication.json"))
    except (GroundworkError, ValueError):
        return None
    return summaries if made_with == settings else None


def _replication_text(base: KnowledgeBase, summaries: dict[str, Any]) -> str:
    n = len(summaries["no-rehearsal"]["seeds"])
    parts = [f"# The paper's experiment on {base.lexicon.name}, {n} seeds"]
    for summary in summaries.values():
        parts.append(report.run_text(summary, summary["reading"]))
        parts.append(_restart_text(summary["restarts"]))
    parts += ["## At the end of the curriculum, without and with rehearsal"]
    parts += [report.comparison_table(summaries)]
    return "\n\n".join(parts)


def _restart_text(restarts: dict[str, Any]) -> str:
    if not restarts["budget"]:
        return "No restarts: every seed is its first attempt (--restart-stuck N restarts them)."
    return (
        f"Restarts (criterion: {restarts['criterion']}; budget {restarts['budget']} a seed): "
        f"{restarts['restarts']} restarts of {restarts['restarted_seeds']} seeds; "
        f"{restarts['still_stuck']} seeds still stuck after the budget."
    )


def _replicate_readings(
    base: KnowledgeBase,
    grid_file: str,
    seeds: range,
    restarts: int,
    out: Path,
    force: bool,
    output_format: str,
    quiet: bool,
) -> None:
    from groundwork.app.readings import replicate_readings
    from net.readings import grid, load_grid

    readings = grid() if grid_file == "default" else load_grid(Path(grid_file))
    bars: list[Any] = []

    def started(reading: Reading, iterations: int) -> Progress | None:
        for bar in bars:
            bar.close()
        bars.clear()
        bars.append(_bar(iterations, len(seeds), quiet, reading.name))
        return bars[0].update

    try:
        result = replicate_readings(base, readings, seeds, restarts=restarts, started=started)
    finally:
        for bar in bars:
            bar.close()
    data = result.as_dict()
    text = report.readings_text(data)
    with files.run_directory(out, force=force, kind="readings") as staging:
        files.write_text(staging / "readings.md", text + "\n")
        files.write_json(staging / "readings.json", data)
    if output_format == "json":
        echo_json(data)
        return
    click.echo(text)
    click.echo(f"\n{result.seconds:.1f} s; wrote readings.md and readings.json to {out}")


@contextmanager
def _progress(iterations: int, n_seeds: int, quiet: bool, label: str = "") -> Iterator[Progress]:
    """A progress bar on stderr (none when quiet or not a terminal), as a progress callback."""
    with _bar(iterations, n_seeds, quiet, label) as bar:
        yield bar.update


def _bar(iterations: int, n_seeds: int, quiet: bool, label: str = "") -> tqdm:
    desc = f"{label + ': ' if label else ''}{n_seeds} seed{'s' * (n_seeds > 1)}"
    return tqdm(
        total=iterations,
        unit="it",
        unit_scale=True,
        desc=desc,
        file=sys.stderr,
        disable=True if quiet else None,
        leave=False,
    )
