"""``kb evaluate``: success rates of a lexicon's words on the robot, over many seeds.

The workflow is :func:`groundwork.app.evaluate.evaluate`; this module parses, calls, renders.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import click
from tqdm import tqdm

from groundwork import files
from groundwork.cli.common import (
    echo_json,
    format_option,
    load_base,
    paths_argument,
    quiet_option,
)
from groundwork.cli.options import MAX_CLUTTER, MAX_SEEDS, MAX_WORKERS, NonEmptyPath, count
from groundwork.cli.robot import robot_option


@click.command()
@paths_argument
@robot_option
@click.option(
    "--seeds",
    type=count(MAX_SEEDS),
    default=100,
    show_default=True,
    help="Episodes per word: seeds 0 to N-1, each its own randomised scene.",
)
@click.option(
    "--scenes",
    "scenes_path",
    type=NonEmptyPath(dir_okay=False),
    help="A scene ranges YAML file (what each seed's scene is drawn from).",
)
@click.option("--words", help="Comma-separated words to evaluate [default: every word].")
@click.option(
    "--clutter",
    type=count(MAX_CLUTTER, minimum=0),
    default=0,
    show_default=True,
    help="Also run every seed's scene with N more objects around the object (seeded), its"
    " rates reported beside.",
)
@click.option(
    "--out",
    type=NonEmptyPath(file_okay=False),
    help="Where to write report.json and report.md [default: runs/evaluate-<robot>].",
)
@click.option("--force", is_flag=True, help="Replace the output directory if it exists.")
@click.option(
    "--workers",
    type=count(MAX_WORKERS),
    default=1,
    show_default=True,
    help="Episodes at once: 1 runs them here; more start a local Ray (the cluster extra),"
    " whose start is said.",
)
@click.option("--address", help="An existing Ray cluster to run on (ray://host:port or auto).")
@format_option("text", "json")
@quiet_option
def evaluate(
    paths: tuple[Path, ...],
    robot: str,
    seeds: int,
    scenes_path: Path | None,
    words: str | None,
    clutter: int,
    out: Path | None,
    force: bool,
    workers: int,
    address: str | None,
    output_format: str,
    quiet: bool,
) -> None:
    """Success rates of every word over many episodes on the simulated robot.

    Runs each word (or those of --words) once per seed, seed k in the scene it draws (object
    place, size, mass, friction within the ranges of --scenes), and writes, per word and per
    level, the rate of every motor program and of the whole word with its 95 % (Wilson)
    interval and the failure reasons counted, as report.json and report.md (--format json
    prints the JSON). With --clutter N every word also runs in each seed's scene with N more
    objects around the object (cubes and cans, seeded), judged on them too; its rates stand
    beside the single-object ones ("cluttered" in JSON). Episodes run here, one at a time,
    unless --workers N (N > 1) or --address runs them in parallel on Ray (pip install -e
    '.[cluster]'; its start, some seconds, is said); the report is the same for any
    --workers. Progress goes to standard error: a bar on a terminal, a line every 10 s or so
    otherwise.
    """
    from groundwork.app.evaluate import evaluate as run_evaluation
    from groundwork.app.evaluate import markdown
    from sim.scene_ranges import SceneRanges, load_scene_ranges

    base = load_base(paths)
    chosen = None if words is None else [word.strip() for word in words.split(",") if word.strip()]
    if chosen == []:
        raise click.BadParameter(f"{words!r} names no word", param_hint="'--words'")
    for word in chosen or []:
        base.expand(word)  # an unknown word is refused before anything runs
    ranges = load_scene_ranges(scenes_path) if scenes_path else SceneRanges()
    out = out or Path("runs") / f"evaluate-{robot}"
    with files.run_directory(out, force=force, kind="evaluation") as staging:
        total = seeds * len(chosen or base.names) * (2 if clutter else 1)
        with _progress(total, quiet) as progress:
            report = run_evaluation(
                base, chosen, robot=robot, seeds=seeds, ranges=ranges, workers=workers,
                address=address, on_progress=progress, clutter=clutter,
            )  # fmt: skip
        text = markdown(report)
        files.write_json(staging / "report.json", report.as_json())
        files.write_text(staging / "report.md", text)
    summary = (
        f"{total} episodes on {report.workers} worker{'s' * (report.workers > 1)}"
        f" in {report.wall_time:.1f} s"
    )
    if report.ray_start is not None:
        summary += f" (of which {report.ray_start:.1f} s starting Ray and its workers)"
    if output_format == "json":
        echo_json(report.as_json())
        click.echo(summary, err=True)
    else:
        click.echo(text, nl=False)
        click.echo(f"\n{summary}")
    for name in ("report.json", "report.md"):
        click.echo(f"wrote {out / name}", err=output_format == "json")


PROGRESS_EVERY = 10.0
"""s between progress lines when standard error is not a terminal (a log)."""


@contextmanager
def _progress(total: int, quiet: bool) -> Iterator[Callable[[int, int], None]]:
    """A progress callback: a bar on a terminal (left in place when done, no escape codes
    after it), a line every ``PROGRESS_EVERY`` seconds and at the end otherwise."""
    if quiet:
        yield lambda done, _total: None
        return
    if sys.stderr.isatty():
        with tqdm(total=total, unit="episode", file=sys.stderr) as bar:
            yield lambda done, _total: bar.update(done - bar.n)
        return
    started = time.perf_counter()
    last = [started]

    def line(done: int, _total: int) -> None:
        now = time.perf_counter()
        if now - last[0] >= PROGRESS_EVERY or done == total:
            last[0] = now
            click.echo(f"kb: {done}/{total} episodes, {now - started:.0f} s", err=True)

    yield line
