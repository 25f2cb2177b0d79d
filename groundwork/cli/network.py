"""``kb train``, ``kb activate`` and ``kb replicate``: the grounding network.

This module is imported only when one of these commands runs, so it may import torch (through
``net``) at the top.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Literal, TypeVar, get_args, get_origin

import click
from tqdm import tqdm

import net
from groundwork import files
from groundwork.app import network as workflows
from groundwork.cli.common import (
    echo_json,
    format_option,
    load_base,
    paths_argument,
    quiet_option,
    word_argument,
)
from groundwork.cli.options import (
    MAX_SEEDS,
    MAX_WORKERS,
    SEED,
    NonEmptyPath,
    check_seed_span,
    count,
    setting_type,
)
from groundwork.cli.progress import LogLines, progress
from groundwork.listing import counted
from kb.knowledge import KnowledgeBase
from kb.load import load
from kb.objects import load_catalogue
from net import report
from net.architecture import ARCHITECTURES
from net.config import Presentation
from net.curriculum import Progress
from net.errors import ConfigError
from net.readings import Reading
from sim.names import MOTOR_PROGRAM_NAMES

F = TypeVar("F", bound=Callable[..., Any])


MAX_RESTARTS = 100
"""The most times ``kb replicate --restart-stuck`` trains one stuck seed again."""


def load_network_base(paths: tuple[Path, ...]) -> KnowledgeBase:
    """The lexicon at ``paths`` for the network commands: a primitive without a motor program
    (a grounded dictionary's) is accepted, since the network needs none; a motor program the
    robot does not have is still an error. ``kb run`` requires them all."""
    return load(paths or None, motors=MOTOR_PROGRAM_NAMES, require_motors=False)


def config_options(command: F) -> F:
    """A ``--option`` for every field of ``TrainingConfig``; given ones override ``--config``.
    Their defaults are ``kb train``'s (``workflows.TRAIN_DEFAULTS`` over the paper's)."""
    for name, field in reversed(net.TrainingConfig.model_fields.items()):
        flag = name.replace("_", "-")
        default = workflows.TRAIN_DEFAULTS.get(name, field.default)
        paper = "" if default == field.default else f"; the paper's: {field.default}"
        description = field.description or name
        text = f"{description[0].upper()}{description[1:]}. [default: {default}{paper}]"
        if name == "model":
            choices = click.Choice(ARCHITECTURES.names())
            option = click.option(f"--{flag}", name, type=choices, default=None, help=text)
        elif field.annotation is bool:
            option = click.option(f"--{flag}/--no-{flag}", name, default=None, help=text)
        elif get_origin(field.annotation) is Literal:
            choices = click.Choice(get_args(field.annotation))
            option = click.option(f"--{flag}", name, type=choices, default=None, help=text)
        else:
            option = click.option(
                f"--{flag}", name, type=setting_type(field), default=None, help=text
            )
        command = option(command)
    return command


def _overrides(settings: dict[str, Any]) -> dict[str, Any]:
    return {name: value for name, value in settings.items() if value is not None}


def seeds_option(default: int) -> Callable[[F], F]:
    return click.option(
        "--seeds",
        "n_seeds",
        type=count(MAX_SEEDS),
        default=default,
        show_default=True,
        help="How many seeds (networks) to train.",
    )


first_seed_option = click.option(
    "--first-seed",
    type=SEED,
    default=0,
    show_default=True,
    help="The first seed: the seeds are FIRST, FIRST+1, and so on.",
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
    type=NonEmptyPath(dir_okay=False),
    help="A YAML file of training settings (see docs/network.md).",
)
@click.option(
    "--out",
    type=NonEmptyPath(file_okay=False),
    help="Where to write checkpoints, summary.json and figures, whole [default: "
    "runs/train-<lexicon name>, the name made a safe file name].",
)
@force_option
@format_option("text", "json")
@quiet_option
@click.option(
    "--objects",
    type=NonEmptyPath(dir_okay=False),
    help="Also train the perceptual pathway on this object catalogue (kb decide uses it).",
)
@click.option(
    "--workers",
    type=count(MAX_WORKERS),
    default=1,
    show_default=True,
    help="Processes to share the seeds among (the result is the same).",
)
@click.option(
    "--figures/--no-figures",
    default=False,
    show_default=True,
    help="Also draw the RMSE figures (PNG; matplotlib takes about a second).",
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
    workers: int,
    figures: bool,
    **settings: Any,
) -> None:
    """Train the grounding network on a lexicon, level by level, once per seed.

    Prints each stage's RMSE over seeds, retention and fidelity (exact set and exact
    sequence); writes a checkpoint per seed (seed-K.safetensors and seed-K.json) and
    summary.json to --out, and with --figures the RMSE figures. --model recurrent trains the
    recurrent network, which produces a word's primitives in order.

    By default with rehearsal and 16 hidden units, the reading that learned several lexicons
    best (docs/network.md; kb replicate keeps the paper's: --no-rehearse --hidden 8). A run
    that leaves a word not exactly grounded says so on its last line, with what to try.
    """
    base = load_network_base(paths)
    catalogue = load_catalogue(objects) if objects is not None else None
    config = workflows.train_config(config_file, _overrides(settings))
    out = out or workflows.default_output(base)
    check_seed_span(first_seed, n_seeds)
    seeds = range(first_seed, first_seed + n_seeds)
    if config.model == "dictionary":
        _train_dictionary(base, config, seeds, out, force, output_format, quiet, objects, workers)
        return
    result = workflows.train(
        base,
        config,
        seeds,
        out,
        force=force,
        figures=figures,
        objects=catalogue,
        workers=workers,
        meter=_meter(quiet, {"": config}, workers),
    )
    summary = result.summary
    if output_format == "json":
        echo_json(summary)
        return
    model = "" if config.model == "mlp" else f", {config.model} network"
    click.echo(
        f"# {base.lexicon.name}: {report.seeds_phrase(len(seeds))}{model}, {result.seconds:.1f} s\n"
    )
    click.echo(report.train_text(summary) + "\n")
    if catalogue is not None:
        from groundwork.cli.decide import (
            perception_text,  # it brings the robot's options: only here
        )

        click.echo(perception_text(summary["perception"]) + "\n")
    written = "summary.json and figures" if figures else "summary.json"
    checkpoints = f"checkpoint{'s' * (len(seeds) != 1)}"
    click.echo(f"wrote {len(seeds)} {checkpoints}, {written} to {out}")
    warning = fidelity_warning(summary)
    if warning:
        click.echo(warning)


def fidelity_warning(summary: dict[str, Any]) -> str | None:
    """The last line of a run that left some word not exactly grounded: how far, and what to
    try (None when every word of every seed is exact)."""
    kind = "exact_set" if summary["model"] == "mlp" else "exact_sequence"
    levels = summary["levels"]
    last = levels[-1][kind]
    if all(last[level["name"]]["mean"] == 1 for level in levels):
        return None
    shown = ", ".join(f"{level['name']} {last[level['name']]['mean']:.2f}" for level in levels)
    config = summary["config"]
    tries = []
    if not config["rehearse"]:
        tries.append("--rehearse (without it each stage overwrites the words before it)")
    if config["hidden"] < 16:
        tries.append(f"--hidden 16 (now {config['hidden']})")
    tries.append("kb replicate --restart-stuck 3 if only some seeds fail")
    what = "set" if kind == "exact_set" else "sequence"
    return (
        f"warning: fidelity below 1: not every word ends as its expansion's exact {what} "
        f"(share of words per level: {shown}); try " + "; ".join(tries)
    )


def _train_dictionary(
    base: KnowledgeBase,
    config: net.TrainingConfig,
    seeds: range,
    out: Path,
    force: bool,
    output_format: str,
    quiet: bool,
    objects: Path | None,
    workers: int,
) -> None:
    """``kb train --model dictionary``: one network and its control, progress per level."""
    from groundwork.app import scale

    for given, name in (
        (len(seeds) > 1, "--seeds"),
        (objects, "--objects"),
        (workers > 1, "--workers"),
    ):
        if given:
            raise ConfigError(
                name,
                "the dictionary model trains one network (and its control) in one process",
                f"leave out {name}; train another seed with --first-seed",
            )
    total = min(len(base.levels), config.levels or len(base.levels))
    with _bar(total, 1, quiet, "levels") as bar:
        kept = scale.progress_directory(out)
        if kept.is_dir() and not quiet:
            click.echo(f"resuming from the progress kept in {kept} if it is this run's", err=True)
        result = scale.train(base, config, seeds[0], out, force=force, progress=bar.update)
    summary = result.summary
    if output_format == "json":
        echo_json(summary)
        return
    click.echo(dictionary_text(summary) + "\n")
    resumed = f" (resumed at level {result.resumed_at})" if result.resumed_at else ""
    click.echo(f"wrote the checkpoint, summary.json and depth.png to {out}{resumed}")


DEPTHS = (0, 1, 2, 5, 10, 20, 50, 100, 200, 300, 400, 500)
"""Levels the text report shows (and the last one)."""
OVERALL = ("precision", "recall", "f1", "exact", "discriminability", "f1_at_end", "exact_at_end")


def dictionary_text(summary: dict[str, Any]) -> str:
    """The dictionary report as markdown: the figures over the lexicon, then by depth (a run
    still going, read from its kept progress, has no figures at the end: shown as —)."""
    levels, control = summary["levels"], summary["control"]["levels"]
    lines = [
        f"# {summary['lexicon']['name']}: {summary['words']:,} words, {summary['primitives']:,} "
        f"primitives, {len(levels)} levels, combine {summary['config']['combine']}, "
        f"{summary['seconds']:.0f} s",
        "",
        "| | precision | recall | F1 | exact | discriminability | F1 at the end | exact at the "
        "end |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, figures in (
        ("grounding transfer", summary["overall"]),
        ("control (symbolic targets)", summary["control"]["overall"]),
    ):
        lines.append(f"| {name} | " + " | ".join(_figure(figures, k) for k in OVERALL) + " |")
    lines += [
        "",
        "| level | words | median primitives | F1 | exact | discriminability | targets' F1 | F1 at "
        "the end | control F1 | control exact | control discriminability |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    shown = sorted({d for d in DEPTHS if d < len(levels)} | {len(levels) - 1})
    for d in shown:
        lv, c = levels[d], control[d]
        cells = [_figure(lv, k) for k in ("f1", "exact", "discriminability")]
        cells += [_figure(lv["target"], "f1"), _figure(lv.get("at_end", {}), "f1")]
        cells += [_figure(c, k) for k in ("f1", "exact", "discriminability")]
        lines.append(
            f"| {lv['name']} | {lv['words']:,} | {lv['primitives']['median']:g} | "
            + " | ".join(cells)
            + " |"
        )
    curves = summary.get("forgetting", []), summary["control"].get("forgetting", [])
    if curves[0]:
        lines += [
            "",
            "Forgetting: mean F1 of the levels so far, measured after the level named (just "
            "after each level in brackets)",
            "",
            "| after | transfer | control |",
            "|---|---|---|",
        ]
        for mine, theirs in zip(*curves, strict=True):
            lines.append(
                f"| {mine['name']} | {mine['mean_f1']:.3f} ({mine['mean_f1_then']:.3f}) | "
                f"{theirs['mean_f1']:.3f} ({theirs['mean_f1_then']:.3f}) |"
            )
    return "\n".join(lines)


def _figure(figures: dict[str, Any], key: str) -> str:
    return f"{figures[key]:.3f}" if key in figures else "—"


@click.command()
@word_argument
@paths_argument
@click.option(
    "--checkpoint",
    type=NonEmptyPath(),
    required=True,
    help="A directory written by kb train.",
)
@click.option(
    "--network-seed",
    type=SEED,
    help="Which network, when the checkpoint holds several seeds.",
)
@format_option("text", "json")
@quiet_option
def activate(
    word: str,
    paths: tuple[Path, ...],
    checkpoint: Path,
    network_seed: int | None,
    output_format: str,
    quiet: bool,  # no progress to show, but every command takes -q
) -> None:
    """What the network produces for WORD: the primitives in order (the recurrent network's
    steps; the 2011 network's active outputs), every output at every step, and WORD's
    symbolic expansion beside them."""
    base = load_network_base(paths)
    result = workflows.activate(base, word, checkpoint, network_seed)
    if output_format == "json":
        echo_json(result.as_json())
        return
    click.echo(f"{word} ({result.level}), {result.architecture} network, seed {result.seed}")
    width = max(map(len, result.steps[0]))
    for k, step in enumerate(result.steps):
        if len(result.steps) > 1:
            chosen = max(step, key=step.__getitem__)
            click.echo(f"step {k + 1}: {chosen}")
        for name, value in step.items():
            bar = "█" * round(20 * value)
            mark = "  active" if value > result.threshold and len(result.steps) == 1 else ""
            mark = "  highest" if len(result.steps) > 1 and name == chosen else mark
            click.echo(f"  {name:<{width}}  {value:.4f}  {bar:<20}{mark}")
    click.echo(f"generated: {' '.join(result.generated) or '(none)'}")
    click.echo(f"expansion: {' '.join(result.sequence)}")
    click.echo(result.legend)
    if result.sequence_exact:
        click.echo("the expansion's sequence, exactly")
    elif result.grounded_exactly:
        click.echo("the expansion's primitives, NOT in its order")
    else:
        click.echo("NOT the expansion's primitives")


@click.command()
@paths_argument
@seeds_option(1000)
@first_seed_option
@click.option(
    "--out",
    type=NonEmptyPath(file_okay=False),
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
    type=count(MAX_RESTARTS, 0),
    default=0,
    show_default=True,
    help="Train a stuck seed again from new random streams, up to this many times; every "
    "restart is counted in the report.",
)
@click.option(
    "--table-factor",
    type=click.FloatRange(min=1.0, min_open=True),
    help="With --readings: the Table I claim holds when every stage ends within this factor of "
    "the paper's RMSE either way [default: 2, net.readings.TABLE_FACTOR]; the report also "
    "gives the claim at 2, 3 and 4.",
)
@click.option(
    "--model",
    type=click.Choice(ARCHITECTURES.names()),
    default="mlp",
    show_default=True,
    help="Also train this architecture (its own defaults, with and without rehearsal) and "
    "compare it with the 2011 network: RMSE, exact-set and exact-sequence fidelity.",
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
    table_factor: float | None,
    model: str,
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
    check_seed_span(first_seed, n_seeds)
    seeds = range(first_seed, first_seed + n_seeds)
    if grid_file is not None:
        out = out or Path("runs/readings")
        files.check_writable(out, directory=True)
        _replicate_readings(base, grid_file, seeds, restarts, table_factor, out, force,
                            output_format, quiet)  # fmt: skip
        return
    if table_factor is not None:
        raise click.UsageError("--table-factor applies to --readings only")
    out = out or Path("runs/replication")
    result = workflows.replicate(
        base,
        seeds,
        out,
        model=model,
        presentation=presentation,
        restarts=restarts,
        force=force,
        meter=_meter(quiet, workflows.replication_setups(model, presentation)),
    )
    if output_format == "json":
        echo_json(result.summaries)
        return
    click.echo(result.text)
    if result.kept:
        click.echo(
            f"\nkept {out}: it holds this replication already (same lexicon, seeds and "
            "settings); pass --force to train it again"
        )
    else:
        click.echo(f"\nwrote figures, replication.md, replication.json and checkpoints to {out}")


def _replicate_readings(
    base: KnowledgeBase,
    grid_file: str,
    seeds: range,
    restarts: int,
    table_factor: float | None,
    out: Path,
    force: bool,
    output_format: str,
    quiet: bool,
) -> None:
    from groundwork.app.readings import replicate_readings
    from net.readings import TABLE_FACTOR, grid, load_grid

    readings = grid() if grid_file == "default" else load_grid(Path(grid_file))
    bars: list[Any] = []

    def started(reading: Reading, iterations: int) -> Progress | None:
        for bar in bars:
            bar.close()
        bars.clear()
        bars.append(_bar(iterations, len(seeds), quiet, reading.name))
        return bars[0].update

    try:
        result = replicate_readings(base, readings, seeds, restarts=restarts, started=started,
                                    table_factor=table_factor or TABLE_FACTOR)  # fmt: skip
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


def _meter(
    quiet: bool, configs: Mapping[str, net.TrainingConfig] | None = None, workers: int = 1
) -> workflows.Meter:
    """Progress bars on stderr (none when quiet or not a terminal) for the workflows; before a
    run of one of ``configs`` (by the workflow's label) whose kernels are not compiled yet, one
    line saying that it compiles them, and where."""

    @contextmanager
    def meter(label: str, iterations: int, n_seeds: int) -> Iterator[Progress]:
        config = (configs or {}).get(label)
        if config is not None and not quiet and sys.stderr.isatty():
            _say_compiling(config, n_seeds, workers)
        with _bar(iterations, n_seeds, quiet, label) as bar:
            yield bar.update

    return meter


def _say_compiling(config: net.TrainingConfig, n_seeds: int, workers: int) -> None:
    from net import compiled
    from net.architecture import architecture

    if not compiled.ready(config, n_seeds, workers):
        seconds = architecture(config.model).compile_seconds
        click.echo(
            f"compiling the {config.model} network's kernels, once (~{seconds:.0f} s), into "
            f"{compiled.cache_path()} ('kb cache warm' compiles every one ahead)",
            err=True,
        )


def _bar(iterations: int, n_seeds: int, quiet: bool, label: str = "") -> tqdm | LogLines:
    desc = f"{label + ': ' if label else ''}{counted(n_seeds, 'seed')}"
    return progress(iterations, desc, quiet=quiet, unit="iterations")
