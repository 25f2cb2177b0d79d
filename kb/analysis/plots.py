"""Figures of an analysis, drawn headless (matplotlib's ``Figure``, no display, no pyplot state)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING

from groundwork import files

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from kb.analysis.depth import LexiconAnalysis
    from kb.analysis.dictionary import DictionaryAnalysis


def _figure() -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(7, 4), layout="constrained")


def _save(figure: Figure, directory: Path, name: str) -> Path:
    path = directory / f"{name}.png"
    with files.atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=120, format="png")
    return path


NAMED_LEVELS = 20
"""Up to this many levels the axis names them (BG, HG1, …); beyond, it numbers them."""
LARGEST_PLOTTED = 10**308
NAMED_PRIMITIVES = 30
"""Primitives shown in ``reach.png``, most-reaching first."""


def _levels_axis(axes: Axes, names: list[str]) -> list[int]:
    """Positions 0, 1, … for the levels, labelled by name when there are few."""
    positions = list(range(len(names)))
    if len(names) <= NAMED_LEVELS:
        axes.set_xticks(positions, names)
        axes.set_xlabel("level")
    else:
        from matplotlib.ticker import MaxNLocator

        axes.xaxis.set_major_locator(MaxNLocator(integer=True))
        axes.set_xlabel("level (0 is BG)")
    return positions


def _plottable(count: int) -> float:
    """A count as a float, capped where floats end (expansions can pass 10^308)."""
    return float(min(count, LARGEST_PLOTTED))


def plot_lexicon(analysis: LexiconAnalysis, directory: Path) -> list[Path]:
    """``levels.png`` (words and mean fan-in per level), ``expansion.png`` (expansion size of
    every word by level) and ``reach.png`` (share of defined words each primitive grounds, for
    the 30 that ground most)."""
    names = [level.name for level in analysis.levels]
    paths = []

    figure = _figure()
    axes = figure.subplots()
    positions = _levels_axis(axes, names)
    axes.bar(positions, [level.words for level in analysis.levels], color="tab:blue")
    axes.set(ylabel="words", title=f"{analysis.name}: words per level")
    fan_in = axes.twinx()
    fan_in.plot(positions, [lv.mean_fan_in for lv in analysis.levels], "o-", color="tab:orange")
    fan_in.set_ylabel("mean fan-in (words per description)", color="tab:orange")
    paths.append(_save(figure, directory, "levels"))

    figure = _figure()
    axes = figure.subplots()
    by_level = [
        [_plottable(w.expansion_size) for w in analysis.words if w.level == level.index]
        for level in analysis.levels
    ]
    axes.boxplot(by_level, positions=_levels_axis(axes, names), manage_ticks=False)
    axes.set_yscale("log")
    axes.set(ylabel="primitives in the flat expansion", title="expansion size")
    paths.append(_save(figure, directory, "expansion"))

    figure = _figure()
    axes = figure.subplots()
    shown = analysis.reach[:NAMED_PRIMITIVES]
    axes.bar([r.primitive for r in shown], [100 * r.share for r in shown])
    title = "what each primitive carries"
    if len(analysis.reach) > len(shown):
        title += f" (the {len(shown)} that carry most, of {len(analysis.reach):,})"
    axes.set(ylabel="% of defined words reaching it", title=title)
    axes.tick_params(axis="x", labelrotation=90)
    paths.append(_save(figure, directory, "reach"))
    return paths


def plot_dictionary(analysis: DictionaryAnalysis, directory: Path) -> list[Path]:
    """``structure.png`` (dictionary, kernel, core, satellites, grounding set and its lower
    bound), ``components.png`` (sizes of the kernel's strongly connected components) and
    ``curriculum.png`` (words per level of the induced curriculum)."""
    paths = []
    grounding = analysis.grounding_set
    parts = {
        "dictionary": len(analysis.words),
        "kernel": len(analysis.kernel),
        "core": len(analysis.core),
        "satellites": len(analysis.satellites),
        "grounding set": grounding.size,
        "lower bound": grounding.lower_bound,
    }
    figure = _figure()
    axes = figure.subplots()
    bars = axes.bar(list(parts), list(parts.values()), color="tab:blue")
    axes.bar_label(bars, labels=[f"{n:,}" for n in parts.values()])
    axes.set_yscale("log")
    axes.set(ylabel="words", title=f"{analysis.name}: latent structure")
    paths.append(_save(figure, directory, "structure"))

    figure = _figure()
    axes = figure.subplots()
    sizes = Counter(analysis.component_sizes)
    axes.loglog(list(sizes), list(sizes.values()), "o")
    axes.set(
        xlabel="words in the component",
        ylabel="components",
        title="strongly connected components of the kernel",
    )
    paths.append(_save(figure, directory, "components"))

    figure = _figure()
    axes = figure.subplots()
    axes.bar(
        [level.name for level in analysis.curriculum], [len(lv.words) for lv in analysis.curriculum]
    )
    axes.set_yscale("log")
    axes.set(xlabel="level", ylabel="words", title="curriculum induced by the grounding set")
    axes.tick_params(axis="x", labelrotation=90)
    paths.append(_save(figure, directory, "curriculum"))
    return paths
