"""``kb analyze``, ``kb ground`` and ``kb import``: grounding depth, and what a dictionary must
ground directly."""

from __future__ import annotations

import functools
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TypeVar

import click

from groundwork.app.analysis import analyse_dictionary, ground_dictionary, import_dictionary
from groundwork.cli.common import (
    echo_json,
    format_option,
    paths_argument,
    quiet_option,
)
from groundwork.cli.options import (
    SEED,
    FiniteFloatRange,
    NonEmptyPath,
    count,
    figures_option,
    renamed_option,
)
from groundwork.errors import OutputError
from groundwork.extras import require
from groundwork.listing import counted
from kb.analysis.budget import DEFAULT_BUDGET, Budget
from kb.analysis.depth import DEFAULT_PRIMITIVES_LIMIT, analyze_lexicon
from kb.analysis.importers import IMPORTERS, Importer, ImportOption, importer
from kb.analysis.report import (
    dictionary_json,
    dictionary_text,
    indistinguishable_warnings,
    lexicon_json,
    lexicon_text,
)
from kb.errors import UsageError
from kb.load import load

T = TypeVar("T")

MAX_MOVES = 1_000_000_000
"""The most simulated annealing moves one search makes (200 times the default)."""

MAX_ROUNDS = 10_000
"""The most rounds of swaps, linear relaxations or integer programs (50 times --exact's)."""

MAX_NODES = 100_000_000
"""The most branch-and-bound nodes an integer program explores (1,000 times --exact's)."""


def budget_options(command: Callable[..., T]) -> Callable[..., T]:
    """The grounding-set search's options, handed to the command as ``budget`` and ``exact``."""
    options = [
        click.option(
            "--exact",
            is_flag=True,
            help="Run the lower bound's integer programs to optimality (or their budget): "
            "proves the set minimum or says how far it may be.",
        ),
        click.option("--seed", type=SEED, default=DEFAULT_BUDGET.seed,
                     show_default=True, help="Seed of the simulated annealing."),
        click.option("--moves", type=count(MAX_MOVES, 0), default=DEFAULT_BUDGET.moves,
                     show_default=True, help="Simulated annealing moves (0: the greedy set)."),
        click.option("--swap-rounds", type=count(MAX_ROUNDS, 0),
                     default=DEFAULT_BUDGET.swap_rounds, show_default=True,
                     help="Rounds of two-for-one and one-for-one swaps after the annealing."),
        click.option("--linear-rounds", type=count(MAX_ROUNDS, 0), default=None,
                     help="Linear relaxations solved first to tighten the bound's cycles "
                     f"[default: {DEFAULT_BUDGET.linear_rounds}, "
                     f"{Budget.exact().linear_rounds} with --exact]."),
        click.option("--rounds", type=count(MAX_ROUNDS, 0), default=None,
                     help="Integer programs for the lower bound (0: none) [default: "
                     f"{DEFAULT_BUDGET.rounds}, {Budget.exact().rounds} with --exact]."),
        click.option("--nodes", type=count(MAX_NODES), default=None,
                     help=f"Branch-and-bound nodes per integer program [default: "
                     f"{DEFAULT_BUDGET.nodes:,}, {Budget.exact().nodes:,} with --exact]."),
        click.option("--time-limit", type=FiniteFloatRange(min=0), default=None,
                     help="Safety stop in seconds for the bound's programs, reported when hit "
                     f"[default: none, {Budget.exact().time_limit:.0f} with --exact]; the "
                     "budgets above are counts, so results do not depend on the machine."),
    ]  # fmt: skip

    def wrapper(**kwargs: object) -> T:
        exact = bool(kwargs.pop("exact"))
        keys = ("seed", "moves", "swap_rounds", "linear_rounds", "rounds", "nodes", "time_limit")
        given = {key: kwargs.pop(key) for key in keys}
        given = {key: value for key, value in given.items() if value is not None}
        budget = Budget.exact(**given) if exact else Budget(**given)  # type: ignore[arg-type]
        return command(budget=budget, exact=exact, **kwargs)

    wrapper = functools.update_wrapper(wrapper, command)
    for option in reversed(options):
        wrapper = option(wrapper)
    return wrapper


WARNINGS_SHOWN = 20
"""Groups of indistinguishable words printed on stderr; JSON lists them all."""


class _Progress:
    """Step names and times on stderr, when it is a terminal and not ``--quiet``."""

    def __init__(self, quiet: bool) -> None:
        self.shown = not quiet and sys.stderr.isatty()
        self.seconds: dict[str, float] = {}

    @contextmanager
    def step(self, name: str) -> Iterator[None]:
        if self.shown:
            click.echo(f"{name}…", err=True, nl=False)
        start = time.monotonic()
        yield
        self.seconds[name] = time.monotonic() - start
        if self.shown:
            click.echo(f" {self.seconds[name]:.1f} s", err=True)

    def run(self, name: str, work: Callable[[], T]) -> T:
        with self.step(name):
            return work()


# -- kb analyze --------------------------------------------------------------------------------


@click.command()
@paths_argument
@click.option(
    "--dictionary",
    is_flag=True,
    help="A dictionary (cycles allowed, no primitives needed): kernel, core, satellites, "
    "grounding set and the curriculum it induces.",
)
@format_option("text", "json")
@figures_option(
    "plots_dir",
    old="--plots",
    type=NonEmptyPath(file_okay=False),
    help="Also draw the figures as PNG files in this directory.",
)
@click.option(
    "--solution",
    type=NonEmptyPath(dir_okay=False),
    help="Also write the grounding set here, one word a line (a PACE .gr input: its vertex "
    "numbers, PACE's output format).",
)
@click.option("--force", is_flag=True, help="Replace the --solution file if it exists.")
@budget_options
@click.option(
    "--primitives-limit",
    type=count(None, 0),
    default=DEFAULT_PRIMITIVES_LIMIT,
    show_default=True,
    help="List a word's primitives (set and multiset) only if it has at most this many; "
    "0 lists all. The counts are always given.",
)
@quiet_option
def analyze(
    paths: tuple[Path, ...],
    dictionary: bool,
    output_format: str,
    plots_dir: Path | None,
    solution: Path | None,
    force: bool,
    budget: Budget,
    exact: bool,
    primitives_limit: int,
    quiet: bool,
) -> None:
    """How deep each word's grounding goes (a lexicon), or what a dictionary must ground.

    A lexicon: per word its level, primitives (set and multiset), expansion and tree size and
    dependents; per level the words, expansion sizes and fan-in; the share of words each
    primitive carries; and warnings for words the network cannot tell apart. Motor programs
    are not checked.

    With --dictionary (PATH required): the kernel, core and satellites of the definition
    graph, a grounding set with its lower bound, and the curriculum it induces.
    """
    progress = _Progress(quiet)
    if plots_dir is not None:
        require("kb analyze --plots", "dictionary")
    if dictionary:
        if not paths:
            raise UsageError("kb analyze --dictionary needs the PATH of a dictionary lexicon")
        require("kb analyze --dictionary", "dictionary")
        result = progress.run(
            "analysis",
            lambda: analyse_dictionary(
                paths, budget=budget, exact=exact, solution=solution, force=force
            ),
        )
        data = dictionary_json(result)
        data["seconds"] = {**progress.seconds, **result.seconds}
        if output_format == "json":
            echo_json(data)
        else:
            click.echo(dictionary_text(result))
        if plots_dir is not None:
            from kb.analysis.plots import plot_dictionary

            _plots(lambda: plot_dictionary(result, plots_dir), plots_dir, progress, quiet)
        return
    base = progress.run("loading", lambda: load(paths or None, require_motors=False))
    depth = progress.run(
        "analysis", lambda: analyze_lexicon(base, primitives_limit=primitives_limit)
    )
    if output_format == "json":
        echo_json(lexicon_json(depth))
    else:
        click.echo(lexicon_text(depth))
    warnings = indistinguishable_warnings(depth)
    for warning in warnings[:WARNINGS_SHOWN]:
        click.echo(f"warning: {warning}", err=True)
    if len(warnings) > WARNINGS_SHOWN:
        click.echo(
            f"warning: ... and {len(warnings) - WARNINGS_SHOWN:,} more groups of words the network"
            " cannot tell apart (all of them under 'warnings' in --format json)",
            err=True,
        )
    if plots_dir is not None:
        from kb.analysis.plots import plot_lexicon

        _plots(lambda: plot_lexicon(depth, plots_dir), plots_dir, progress, quiet)


def _plots(
    draw: Callable[[], list[Path]], directory: Path, progress: _Progress, quiet: bool
) -> None:
    try:
        paths = progress.run("plots", draw)
    except OSError as error:
        raise OutputError(directory, error.strerror or str(error)) from None
    if not quiet:
        for path in paths:
            click.echo(f"wrote {path}", err=True)


# -- kb ground ---------------------------------------------------------------------------------


@click.command()
@click.option(
    "--dictionary",
    "paths",
    multiple=True,
    required=True,
    type=NonEmptyPath(),
    help="The dictionary lexicon (a file or a directory; repeat for several).",
)
@renamed_option(
    "--lexicon",
    "--out",
    "out",
    required=True,
    type=NonEmptyPath(dir_okay=False),
    help="The lexicon file to write.",
)
@click.option("--force", is_flag=True, help="Replace the lexicon file if it exists.")
@budget_options
@format_option("text", "json")
@quiet_option
def ground(
    paths: tuple[Path, ...],
    out: Path,
    force: bool,
    budget: Budget,
    exact: bool,
    output_format: str,
    quiet: bool,
) -> None:
    """Write a dictionary as a lexicon: its grounding set as primitives, the rest by level.

    The primitives' motor programs are left empty (WORD: ~) for you to fill in; until then
    `kb validate --no-motors LEXICON` accepts it.
    """
    progress = _Progress(quiet)
    grounded = progress.run(
        "grounding",
        lambda: ground_dictionary(paths, out, budget=budget, exact=exact, force=force),
    )
    result = grounded.analysis
    grounding = result.grounding_set
    if output_format == "json":
        echo_json(
            {
                "out": str(out),
                "primitives": grounding.size,
                "lower_bound": grounding.lower_bound,
                "optimal": grounding.optimal,
                "words": len(result.words),
                "levels": len(result.curriculum),
            }
        )
        return
    bound = "minimum" if grounding.optimal else f"lower bound {grounding.lower_bound:,}"
    click.echo(
        f"wrote {out}: {counted(grounding.size, 'primitive')} (the grounding set, {bound}) and "
        f"{counted(len(result.words) - grounding.size, 'word')} in "
        f"{counted(len(result.curriculum) - 1, 'level')}"
    )


# -- kb import ---------------------------------------------------------------------------------


class _Importers(click.Group):
    """``kb import NAME``: one subcommand per registered importer, built when asked for."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(IMPORTERS.names())

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command:
        return _import_command(importer(cmd_name))


def _import_command(chosen: Importer) -> click.Command:
    """The command of one importer: the common options and the importer's own."""

    def run(out: Path, force: bool, output_format: str, quiet: bool, **options: object) -> None:
        progress = _Progress(quiet)
        done = progress.run(
            f"importing ({chosen.name})",
            lambda: import_dictionary(chosen.name, out, force=force, **options),
        )
        for warning in done.warnings:
            click.echo(f"warning: {warning}", err=True)
        if output_format == "json":
            echo_json({"out": str(done.path), **options_json(options), **done.counts,
                       "warnings": list(done.warnings)})  # fmt: skip
            return
        click.echo(f"wrote {done.path}: {counted(done.counts.get('words', 0), 'word')}")
        for key, value in done.counts.items():
            if isinstance(value, int):
                click.echo(f"  {key.replace('_', ' '):<22}{value:>10,}")

    command = click.Command(
        chosen.name,
        callback=run,
        help=f"Build a dictionary lexicon from {chosen.summary}; writes OUT/{chosen.file_name}. "
        "Then: kb analyze --dictionary OUT.",
        params=[
            click.Option(["--out"], required=True,
                         type=NonEmptyPath(file_okay=False),
                         help=f"Directory to write the dictionary lexicon into (as "
                         f"{chosen.file_name})."),
            click.Option(["--force"], is_flag=True, help="Replace the lexicon if it exists."),
            *map(_click_option, chosen.options),
        ],
    )  # fmt: skip
    return quiet_option(format_option("text", "json")(command))


def _click_option(option: ImportOption) -> click.Option:
    flag = "--" + option.name.replace("_", "-")
    if option.kind == "flag":
        return click.Option([flag, option.name], is_flag=True, help=option.help)
    kinds: dict[str, click.ParamType] = {
        "path": NonEmptyPath(),
        "choice": click.Choice(option.choices),
        "text": click.STRING,
    }
    return click.Option([flag, option.name], type=kinds[option.kind], default=option.default,
                        required=option.required, show_default=option.default is not None,
                        help=option.help)  # fmt: skip


def options_json(options: dict[str, object]) -> dict[str, object]:
    return {key: str(value) if isinstance(value, Path) else value for key, value in options.items()}


import_lexicon = _Importers(
    "import",
    help="Build a dictionary lexicon from another format: NAME is one of the registered "
    "importers (kb import NAME --help for its options).",
)
