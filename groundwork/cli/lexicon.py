"""``kb validate``, ``kb levels``, ``kb expand``, ``kb graph`` and ``kb init``: lexicons."""

from __future__ import annotations

from itertools import islice
from pathlib import Path
from typing import TYPE_CHECKING

import click

from groundwork.cli.common import echo_json, format_option, paths_argument, word_argument
from groundwork.cli.options import NonEmptyPath, count
from kb.diagnostics import CODES
from kb.errors import UsageError
from kb.expansion import MAX_EXPANSION
from kb.formats import github_annotation, to_sarif
from kb.load import load, read
from kb.source import MAX_FILE_BYTES, MAX_WORDS
from kb.starter import write_starter
from sim.names import MOTOR_PROGRAM_NAMES

if TYPE_CHECKING:
    from kb.knowledge import KnowledgeBase

SHOWN_INDENT = 32
"""Tree lines deeper than this are indented no further, their depth written out instead."""

no_motors_option = click.option(
    "--no-motors",
    is_flag=True,
    help="Accept any motor program name, and say nothing of primitives whose motor program is "
    "not given yet (what kb ground writes).",
)

MOTORLESS_SHOWN = 5
"""Primitives named in the warning about those without a motor program."""


def _load(paths: tuple[Path, ...], no_motors: bool) -> KnowledgeBase:
    """The lexicon for a command that runs no robot: a primitive without a motor program is a
    warning here (one line on stderr), an error only where a robot runs it."""
    base = load(
        paths or None, motors=None if no_motors else MOTOR_PROGRAM_NAMES, require_motors=False
    )
    motorless = [word.name for word in base.primitives if word.motor is None]
    if motorless and not no_motors:
        shown = ", ".join(motorless[:MOTORLESS_SHOWN]) + (
            ", …" if len(motorless) > MOTORLESS_SHOWN else ""
        )
        count = f"{len(motorless):,} primitives have" if len(motorless) > 1 else "1 primitive has"
        click.echo(
            f"kb: warning: {count} no motor program yet ({shown}); "
            "kb run, evaluate and decide need one for each",
            err=True,
        )
    return base


@click.command()
@paths_argument
@format_option("text", "json", "sarif", "github")
@click.option("--strict", is_flag=True, help="Warnings count as problems (exit 1).")
@no_motors_option
@click.option(
    "--dictionary", is_flag=True, help="A dictionary: words may define each other in cycles."
)
@click.option("--codes", "list_codes", is_flag=True, help="List every diagnostic code and exit.")
@click.option("--timings", is_flag=True, help="Print the time of each phase on stderr.")
@click.option(
    "--objects",
    type=NonEmptyPath(dir_okay=False),
    multiple=True,
    help="Validate this object catalogue (repeatable); alone, only the catalogues.",
)
@click.option(
    "--max-words",
    type=count(MAX_FILE_BYTES),  # a file holds no more words than bytes
    default=MAX_WORDS,
    show_default=True,
    help="The most words a section or a description of one file may hold.",
)
def validate(
    paths: tuple[Path, ...],
    output_format: str,
    strict: bool,
    no_motors: bool,
    dictionary: bool,
    list_codes: bool,
    timings: bool,
    objects: tuple[Path, ...],
    max_words: int,
) -> None:
    """Find every problem in a lexicon (files or directories of *.yaml; - for standard input).

    Prints each as path:line:col: CODE message, with a hint, then a summary line; or the
    report as JSON, SARIF 2.1.0 or GitHub annotations. Exit 0 when clean, 1 when problems were
    found, 2 for a usage error. With --objects, object catalogues are validated too (codes
    E2xx, W2xx; text or JSON).
    """
    if list_codes:
        from kb.objects import CODES as OBJECT_CODES

        for code, meaning in {**CODES, **OBJECT_CODES}.items():
            click.echo(f"{code}  {meaning}")
        return
    if objects:
        from groundwork.cli.objects import validate_catalogues

        failed = validate_catalogues(objects, output_format, strict)
        if not paths:
            raise click.exceptions.Exit(1 if failed else 0)
    else:
        failed = False
    reading = read(
        paths or None,
        motors=None if no_motors else MOTOR_PROGRAM_NAMES,
        require_motors=not no_motors,
        dictionary=dictionary,
        max_words=max_words,
    )
    report = reading.report
    if timings:
        for phase, seconds in reading.seconds.items():
            click.echo(f"{phase:<8} {seconds:8.3f} s", err=True)
    if output_format == "json":
        echo_json(report.as_json())
    elif output_format == "sarif":
        echo_json(to_sarif(report))
    elif output_format == "github":
        for diagnostic in report.diagnostics:
            click.echo(github_annotation(diagnostic))
        click.echo(report.summary(), err=True)
    else:
        for diagnostic in report.diagnostics:
            click.echo(diagnostic.format())
        click.echo(report.summary())
    failed = failed or not report.ok or (strict and bool(report.warnings))
    raise click.exceptions.Exit(1 if failed else 0)


@click.command()
@paths_argument
@format_option("text", "json")
@no_motors_option
def levels(paths: tuple[Path, ...], output_format: str, no_motors: bool) -> None:
    """The curriculum: one line a level (BG, HG1, HG2, ...), words in declaration order."""
    base = _load(paths, no_motors)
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
@no_motors_option
@click.option(
    "--depth", type=count(None, 0), default=None, help="Show the tree to this depth only."
)
@click.option(
    "--limit",
    type=count(MAX_EXPANSION),
    default=1000,
    show_default=True,
    help="Show at most this many tree lines and primitives of the sequence.",
)
def expand(
    word: str,
    paths: tuple[Path, ...],
    output_format: str,
    no_motors: bool,
    depth: int | None,
    limit: int,
) -> None:
    """What WORD means in primitives: its tree, indented, and the primitive sequence.

    Sizes come from the lexicon's graph, so a word whose expansion runs to billions of
    primitives is shown in part (--limit, --depth) with a note of its whole size.
    """
    base = _load(paths, no_motors)
    expansion = base.expand(word)
    if output_format == "json":
        echo_json({**expansion.as_json(limit, max_depth=depth), "level": base.level_of(word)})
        return
    shown = 0
    for at, node in islice(expansion.tree.walk(depth), limit):
        shown += 1
        indent = "  " * min(at, SHOWN_INDENT) + (f"[depth {at}] " if at > SHOWN_INDENT else "")
        click.echo(f"{indent}{node.word}")
    if shown < expansion.tree_size:
        click.echo(
            f"… {shown:,} of the tree's {expansion.tree_size:,} nodes shown "
            "(--depth, --limit show other parts)"
        )
    sequence = expansion.head(limit)
    more = f" … ({expansion.size:,} primitives in all)" if len(sequence) < expansion.size else ""
    click.echo(f"sequence: {' '.join(sequence)}{more}")
    if more:
        click.echo(f"primitives: {' '.join(expansion.primitives)}")


@click.command()
@paths_argument
@format_option("dot", "mermaid", "json", "pace", default="dot")
@no_motors_option
@click.option(
    "--dictionary",
    is_flag=True,
    help="A dictionary (cycles allowed, PATH required; a .gr file too): --format pace or json.",
)
def graph(paths: tuple[Path, ...], output_format: str, no_motors: bool, dictionary: bool) -> None:
    """The dependency graph (description word -> defined word), levels as ranks; JSON is
    networkx's node-link format; pace is a PACE 2022 instance (.gr), for its solvers, with
    comment lines naming each vertex's word."""
    import networkx as nx

    from kb.analysis.pace import pace_text
    from kb.render import to_dot, to_json, to_mermaid

    if not dictionary:
        base = _load(paths, no_motors)
        if output_format == "pace":
            click.echo(pace_text(base.graph, base.lexicon.name), nl=False)
        elif output_format == "json":
            echo_json(to_json(base))
        else:
            click.echo(to_dot(base) if output_format == "dot" else to_mermaid(base))
        return
    if output_format not in ("pace", "json"):
        raise UsageError("a dictionary has no levels to draw: use --format pace or json")
    if not paths:
        raise UsageError("kb graph --dictionary needs the PATH of a dictionary lexicon")
    from groundwork.app.analysis import dictionary_graph

    name, definitions = dictionary_graph(paths)
    if output_format == "json":
        echo_json(nx.node_link_data(definitions, edges="links"))
    else:
        click.echo(pace_text(definitions, name), nl=False)


@click.command()
@click.argument("directory", type=NonEmptyPath(file_okay=False), default=".")
@click.option("--force", is_flag=True, help="Replace an existing lexicon.yaml.")
def init(directory: Path, force: bool) -> None:
    """Write a small starter lexicon, with comments that explain the format, into DIRECTORY."""
    path = write_starter(directory, force=force)
    click.echo(f"wrote {path}; check it with: kb validate {path}")
