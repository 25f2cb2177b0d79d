"""``kb analyze-net``: the hidden codes of a trained network, and where grounding transfer put
each higher word."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import click

from groundwork.cli.common import echo_json, format_option, load_base, paths_argument, quiet_option
from groundwork.cli.options import SEED, FigureFile, NonEmptyPath, figures_option

if TYPE_CHECKING:
    from net.hidden import Ratio


@click.command("analyze-net")
@click.argument("checkpoint", type=NonEmptyPath())
@paths_argument
@figures_option(
    "plot",
    old="--plot",
    type=FigureFile(),
    default=Path("hidden-pca.png"),
    show_default=True,
    help="Where to draw the PCA of the hidden codes after each stage (.png, .svg or .pdf).",
)
@click.option("--force", is_flag=True, help="Replace the figure if it exists.")
@click.option(
    "--network-seed", "seed", type=SEED, help="The seed the plot shows [default: the first]."
)
@click.option("--codes", is_flag=True, help="With --format json, every seed's codes too.")
@format_option("text", "json")
@quiet_option
def analyze_net(
    checkpoint: Path,
    paths: tuple[Path, ...],
    plot: Path,
    force: bool,
    seed: int | None,
    codes: bool,
    output_format: str,
    quiet: bool,
) -> None:
    """Where grounding transfer puts each higher word among the words that describe it.

    For every seed in CHECKPOINT (a directory written by kb train or kb replicate), the
    hidden code of every word after each stage; for each higher word of k description words,
    its distance to the mean of their codes against its distance to the mean of k unrelated
    words' codes, with 95% intervals over seeds, beside two controls: the same before the word
    is trained, and in networks trained on the expansion's targets directly.
    PATH is the lexicon it was trained on (the paper's by default).
    """
    from groundwork.app.hidden import analyze_network
    from groundwork.errors import OutputExistsError
    from net.report import markdown

    base = load_base(paths)
    if plot.exists() and not force:
        raise OutputExistsError(plot)
    analysis = analyze_network(checkpoint, base, plot, seed)
    if output_format == "json":
        echo_json(analysis.as_dict(codes=codes))
        return
    n = len(analysis.run.seeds)
    rows = [
        [
            p.word,
            p.stage,
            _interval(p.trained.to_description.__dict__),
            _interval(p.trained.to_unrelated_means.__dict__),
            _interval(p.trained.ratio.__dict__),
            f"{p.trained.closer.count}/{p.trained.closer.trials}",
            _ratio(p.untrained),
            _ratio(p.expansion),
            "—" if p.to_other_descriptions is None else _interval(p.to_other_descriptions.__dict__),
        ]
        for p in analysis.placements
    ]
    header = [
        "word",
        "after",
        "to its description (mean of k codes)",
        "to the mean of k unrelated codes",
        "ratio",
        "seeds with ratio < 1",
        "untrained: ratio (seeds < 1)",
        "trained on the expansion: ratio (seeds < 1)",
        "to its level's other descriptions",
    ]
    click.echo(f"# Hidden codes of {checkpoint}: {n} seed{'s' * (n > 1)}, means [95% CI]\n")
    click.echo(markdown(header, rows))
    click.echo(
        "\nk = the word's description length; the baseline is the mean over random k-subsets of "
        "its unrelated words learned by then. untrained: the codes after the stage before the "
        "word's own; trained on the expansion: the same seeds and settings taught the "
        "expansion's primitives directly (after the last stage)."
    )
    click.echo(f"wrote {plot}")


def _ratio(ratio: Ratio | None) -> str:
    if ratio is None:
        return "—"
    return f"{_interval(ratio.ratio.__dict__)} ({ratio.closer.count}/{ratio.closer.trials})"


def _interval(values: dict[str, float]) -> str:
    return f"{values['mean']:.3f} [{values['low']:.3f}, {values['high']:.3f}]"
