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

from groundwork.errors import OutputError
from kb.analysis.depth import DEFAULT_PRIMITIVES_LIMIT, analyze_lexicon
from kb.analysis.dictionary import DictionaryAnalysis, analyze_dictionary
from kb.analysis.grounding_set import DEFAULT_BUDGET, Budget
from kb.analysis.lexicon_writer import grounded_lexicon_text
from kb.analysis.report import (
    dictionary_json,
    dictionary_text,
    indistinguishable_warnings,
    lexicon_json,
    lexicon_text,
)
from kb.cli.common import (
    echo_json,
    format_option,
    paths_argument,
    quiet_option,
    write_text,
)
from kb.errors import UsageError
from kb.load import load, load_dictionary

T = TypeVar("T")


def budget_options(command: Callable[..., T]) -> Callable[..., T]:
    """The grounding-set search's options, handed to the command as ``budget`` and ``exact``."""
    options = [
        click.option(
            "--exact",
            is_flag=True,
            help="Run the lower bound's integer programs to optimality (or their budget): "
            "proves the set minimum or says how far it may be.",
        ),
        click.option("--seed", type=click.IntRange(min=0), default=DEFAULT_BUDGET.seed,
                     show_default=True, help="Seed of the simulated annealing."),
        click.option("--moves", type=click.IntRange(min=0), default=DEFAULT_BUDGET.moves,
                     show_default=True, help="Simulated annealing moves (0: the greedy set)."),
        click.option("--rounds", type=click.IntRange(min=0), default=None,
                     help="Integer programs for the lower bound (0: none) [default: "
                     f"{DEFAULT_BUDGET.rounds}, {Budget.exact().rounds} with --exact]."),
        click.option("--nodes", type=click.IntRange(min=1), default=None,
                     help=f"Branch-and-bound nodes per integer program [default: "
                     f"{DEFAULT_BUDGET.nodes:,}, {Budget.exact().nodes:,} with --exact]."),
        click.option("--time-limit", type=click.FloatRange(min=0), default=None,
                     help="Safety stop in seconds for the bound's programs, reported when hit "
                     f"[default: none, {Budget.exact().time_limit:.0f} with --exact]; the "
                     "budgets above are counts, so results do not depend on the machine."),
    ]  # fmt: skip

    def wrapper(**kwargs: object) -> T:
        exact = bool(kwargs.pop("exact"))
        given = {key: kwargs.pop(key) for key in ("seed", "moves", "rounds", "nodes", "time_limit")}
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
@click.option(
    "--plots",
    "plots_dir",
    type=click.Path(file_okay=False, path_type=Path),
    help="Also draw the figures as PNG files in this directory.",
)
@budget_options
@click.option(
    "--primitives-limit",
    type=click.IntRange(min=0),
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
    if dictionary:
        if not paths:
            raise UsageError("kb analyze --dictionary needs the PATH of a dictionary lexicon")
        result = _analyze_dictionary(paths, budget, exact, progress)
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


def _analyze_dictionary(
    paths: tuple[Path, ...], budget: Budget, exact: bool, progress: _Progress
) -> DictionaryAnalysis:
    lexicon, graph = progress.run("loading", lambda: load_dictionary(paths))
    return progress.run(
        "analysis",
        lambda: analyze_dictionary(graph, name=lexicon.name, budget=budget, exact=exact),
    )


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
    type=click.Path(path_type=Path),
    help="The dictionary lexicon (a file or a directory; repeat for several).",
)
@click.option(
    "--out",
    "out",
    required=True,
    type=click.Path(dir_okay=False, path_type=Path),
    help="The lexicon file to write.",
)
@budget_options
@format_option("text", "json")
@quiet_option
def ground(
    paths: tuple[Path, ...],
    out: Path,
    budget: Budget,
    exact: bool,
    output_format: str,
    quiet: bool,
) -> None:
    """Write a dictionary as a lexicon: its grounding set as primitives, the rest by level.

    The primitives' motor programs are left empty (WORD: ~) for you to fill in; until then
    `kb validate --no-motors OUT` accepts the lexicon.
    """
    progress = _Progress(quiet)
    lexicon, graph = progress.run("loading", lambda: load_dictionary(paths))
    result = progress.run(
        "analysis",
        lambda: analyze_dictionary(graph, name=lexicon.name, budget=budget, exact=exact),
    )
    text = progress.run("writing", lambda: grounded_lexicon_text(lexicon, result))
    write_text(out, text)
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
        f"wrote {out}: {grounding.size:,} primitives (the grounding set, {bound}) and "
        f"{len(result.words) - grounding.size:,} words in {len(result.curriculum) - 1} levels"
    )


# -- kb import ---------------------------------------------------------------------------------


@click.command("import")
@click.argument("source", type=click.Choice(["wordnet"]))
@click.option(
    "--out",
    "out",
    required=True,
    type=click.Path(file_okay=False, path_type=Path),
    help="Directory to write the dictionary lexicon into (as wordnet.yaml).",
)
@click.option(
    "--wordnet-dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("/usr/share/wordnet"),
    show_default=True,
    help="The WordNet 3.0 database files (Debian: apt-get install wordnet-base).",
)
@click.option(
    "--senses",
    type=click.Choice(["all", "first"]),
    default="all",
    show_default=True,
    help="Define a lemma by the glosses of all its senses, or of the first (most frequent) "
    "sense of each part of speech.",
)
@format_option("text", "json")
@quiet_option
def import_lexicon(
    source: str, out: Path, wordnet_dir: Path, senses: str, output_format: str, quiet: bool
) -> None:
    """Build a dictionary lexicon from SOURCE (wordnet: WordNet 3.0).

    Each lemma becomes a word defined by the content words of its glosses; what was merged,
    reduced or dropped is counted and printed. Then: kb analyze --dictionary OUT.
    """
    from kb.analysis.wordnet import import_wordnet, read_wordnet, wordnet_lexicon_text

    progress = _Progress(quiet)
    wordnet = progress.run("reading WordNet", lambda: read_wordnet(wordnet_dir))
    imported = progress.run(
        "reading glosses",
        lambda: import_wordnet(wordnet, senses="all" if senses == "all" else "first"),
    )
    path = out / "wordnet.yaml"
    write_text(path, progress.run("writing", lambda: wordnet_lexicon_text(imported, wordnet_dir)))
    counts = imported.counts.as_json()
    if output_format == "json":
        echo_json({"out": str(path), "senses": senses, **counts})
        return
    click.echo(f"wrote {path}: {imported.counts.words:,} words")
    for key, value in counts.items():
        if isinstance(value, int):
            click.echo(f"  {key.replace('_', ' '):<22}{value:>10,}")
