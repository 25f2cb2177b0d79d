"""``kb validate``, ``kb levels``, ``kb expand`` and ``kb graph``: reading and checking lexicons."""

from __future__ import annotations

from pathlib import Path

import click

from kb.cli.common import echo_json, format_option, load_base, paths_argument, word_argument
from kb.diagnostics import CODES
from kb.load import read
from kb.render import to_dot, to_mermaid
from sim.names import MOTOR_PROGRAM_NAMES


@click.command()
@paths_argument
@format_option("text", "json")
@click.option("--strict", is_flag=True, help="Warnings count as problems (exit 1).")
@click.option(
    "--no-motors", is_flag=True, help="Accept primitives whose motor program is not given yet."
)
@click.option(
    "--dictionary", is_flag=True, help="A dictionary: words may define each other in cycles."
)
@click.option("--codes", "list_codes", is_flag=True, help="List every diagnostic code and exit.")
@click.option("--timings", is_flag=True, help="Print the time of each phase on stderr.")
def validate(
    paths: tuple[Path, ...],
    output_format: str,
    strict: bool,
    no_motors: bool,
    dictionary: bool,
    list_codes: bool,
    timings: bool,
) -> None:
    """Find every problem in a lexicon (files or directories of *.yaml).

    Prints each as path:line:col: CODE message, with a hint, then a summary line. Exit 0 when
    clean, 1 when problems were found, 2 for a usage error.
    """
    if list_codes:
        for code, meaning in CODES.items():
            click.echo(f"{code}  {meaning}")
        return
    reading = read(
        paths or None,
        motors=None if no_motors else MOTOR_PROGRAM_NAMES,
        require_motors=not no_motors,
        dictionary=dictionary,
    )
    report = reading.report
    if timings:
        for phase, seconds in reading.seconds.items():
            click.echo(f"{phase:<8} {seconds:8.3f} s", err=True)
    if output_format == "json":
        echo_json(report.as_json())
    else:
        for diagnostic in report.diagnostics:
            click.echo(diagnostic.format())
        click.echo(report.summary())
    failed = not report.ok or (strict and report.warnings)
    raise click.exceptions.Exit(1 if failed else 0)


@click.command()
@paths_argument
@format_option("text", "json")
def levels(paths: tuple[Path, ...], output_format: str) -> None:
    """The curriculum: one line a level (BG, HG1, HG2, ...), words in declaration order."""
    base = load_base(paths)
    if output_format == "json":
        echo_json(
            {
                "levels": [
                    {"name": level.name, "index": level.index, "words": list(level.words)}
                    for level in base.levels
                ]
            }
        )
        return
    width = max(len(level.name) for level in base.levels)
    for level in base.levels:
        click.echo(f"{level.name:<{width}}  {' '.join(level.words)}")


@click.command()
@word_argument
@paths_argument
@format_option("text", "json")
def expand(word: str, paths: tuple[Path, ...], output_format: str) -> None:
    """What WORD means in primitives: its tree, indented, and the primitive sequence."""
    base = load_base(paths)
    expansion = base.expand(word)
    if output_format == "json":
        echo_json({**expansion.as_json(), "level": base.level_of(word)})
        return
    for depth, node in expansion.tree.walk():
        click.echo(f"{'  ' * depth}{node.word}")
    click.echo(f"sequence: {' '.join(expansion.sequence)}")


@click.command()
@paths_argument
@format_option("dot", "mermaid", default="dot")
def graph(paths: tuple[Path, ...], output_format: str) -> None:
    """The dependency graph (description word -> defined word), levels as ranks."""
    base = load_base(paths)
    click.echo(to_dot(base) if output_format == "dot" else to_mermaid(base))
