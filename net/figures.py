"""PNG figures of a run, like the paper's Figs. 3, 5 and 6: RMSE over the iterations of a stage,
the mean over seeds drawn, their spread shaded. Headless (matplotlib's Agg canvas, no pyplot).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from groundwork import files
from net.results import LevelResult, TrainingRun
from net.summary import CLAIM_ITERATION, CLAIM_RMSE, paper_rmse


def stage_figure(
    level: LevelResult, path: Path, paper: float | None = None, title: str | None = None
) -> Path:
    """The RMSE of ``level`` during its own stage, over every seed of the run, with the
    paper's final value (``paper``) starred if given."""
    figure = Figure(figsize=(6.4, 4.0), layout="constrained")
    axes = figure.add_subplot()
    _spread(axes, level.iterations, level.curves[:, -1], "C0", f"{level.name} words")
    axes.axhline(CLAIM_RMSE, color="grey", linestyle="--", linewidth=0.8, label="0.02")
    axes.axvline(CLAIM_ITERATION, color="grey", linestyle=":", linewidth=0.8)
    if paper is not None:
        axes.plot(level.iterations[-1], paper, "k*", label="paper, end of stage")
    n = level.curves.shape[0]
    axes.set_title(title or f"RMSE during the {level.name} stage ({n} seeds)")
    _finish(axes, "iteration of the stage")
    return _save(figure, path)


def retention_figure(run: TrainingRun, path: Path, title: str | None = None) -> Path:
    """Every level's RMSE through the whole curriculum, from the stage that teaches it on: how
    much each later stage undoes."""
    figure = Figure(figsize=(8.0, 4.2), layout="constrained")
    axes = figure.add_subplot()
    offset = 0
    for stage in run.levels:
        for j, earlier in enumerate(run.levels[: stage.level.index + 1]):
            label = earlier.name if stage is earlier else None
            _spread(axes, offset + stage.iterations, stage.curves[:, j], f"C{j}", label)
        offset += run.config.iterations
        axes.axvline(offset, color="grey", linewidth=0.6)
    axes.axhline(CLAIM_RMSE, color="grey", linestyle="--", linewidth=0.8)
    setup = "with rehearsal" if run.config.rehearse else "without rehearsal"
    axes.set_title(title or f"Each level's RMSE through the curriculum, {setup}")
    _finish(axes, "iteration of the curriculum")
    return _save(figure, path)


def write_figures(
    run: TrainingRun, directory: Path, names: Mapping[str, str] | None = None
) -> list[Path]:
    """A stage figure per level (``rmse-<LEVEL>.png`` unless ``names`` maps the level to a
    file name) and ``retention.png``."""
    names = names or {}
    paths = [
        stage_figure(
            level,
            directory / names.get(level.name, f"rmse-{level.name}.png"),
            paper_rmse(run, level.name),
        )
        for level in run.levels
    ]
    return [*paths, retention_figure(run, directory / names.get("retention", "retention.png"))]


def depth_figure(report: Mapping[str, Any], path: Path, title: str | None = None) -> Path:
    """A dictionary run's curves against depth (``kb train --model dictionary``'s report):
    F1 and exact of each level's words just after their level, for grounding transfer, its
    targets and the control trained on the symbolic sets, F1 at the end of the curriculum
    (what later levels undid), discriminability, and the forgetting curve: the F1 of every
    level so far (their sampled words, weighted by the levels' words) measured as later levels
    train, beside what it was just after each level."""
    figure = Figure(figsize=(8.0, 9.0), layout="constrained")
    fidelity, ranks, forgetting = figure.subplots(3, 1, sharex=True)
    levels, control = report["levels"], report["control"]["levels"]
    depth = np.array([level["index"] for level in levels])

    def curve(axes: Axes, values: list[float], label: str, **style: Any) -> None:
        axes.plot(depth, values, label=label, linewidth=1.0, **style)

    curve(fidelity, [lv["f1"] for lv in levels], "transfer: F1", color="C0")
    curve(fidelity, [lv["exact"] for lv in levels], "transfer: exact", color="C0", linestyle=":")
    curve(fidelity, [lv["target"]["f1"] for lv in levels], "transfer's targets: F1", color="C2")
    if all("at_end" in lv for lv in levels):  # not in the figures of a run still going
        curve(
            fidelity, [lv["at_end"]["f1"] for lv in levels], "transfer: F1 at the end", color="C3"
        )
    curve(fidelity, [lv["f1"] for lv in control], "control: F1", color="C1")
    curve(fidelity, [lv["exact"] for lv in control], "control: exact", color="C1", linestyle=":")
    fidelity.set_ylabel("mean over the level's words")
    fidelity.set_ylim(-0.02, 1.02)
    fidelity.legend(loc="best", fontsize="x-small")
    curve(ranks, [lv["discriminability"] for lv in levels], "transfer", color="C0")
    curve(ranks, [lv["discriminability"] for lv in control], "control", color="C1")
    ranks.axhline(0.5, color="grey", linestyle="--", linewidth=0.8, label="chance")
    ranks.set_ylabel("discriminability")
    ranks.legend(loc="best", fontsize="x-small")
    for role, curve_of, color in (
        ("transfer", report.get("forgetting", []), "C0"),
        ("control", report["control"].get("forgetting", []), "C1"),
    ):
        after = [point["after"] for point in curve_of]
        forgetting.plot(
            after, [p["mean_f1"] for p in curve_of], color=color, marker=".", linewidth=1.0,
            label=f"{role}: F1 of the levels so far, then",
        )  # fmt: skip
        forgetting.plot(
            after, [p["mean_f1_then"] for p in curve_of], color=color, linestyle=":",
            linewidth=1.0, label=f"{role}: the same just after each level",
        )  # fmt: skip
    forgetting.set_ylabel("F1, levels so far")
    forgetting.set_ylim(-0.02, 1.02)
    forgetting.set_xlabel("level (depth in the curriculum; forgetting: levels trained)")
    forgetting.legend(loc="best", fontsize="x-small")
    for axes in (fidelity, ranks, forgetting):
        axes.grid(True, alpha=0.2)
    name = report["lexicon"]["name"]
    reading = report["config"]["combine"]
    fidelity.set_title(title or f"{name}: {len(levels)} levels, combine {reading}")
    return _save(figure, path)


def _spread(axes: Axes, x: np.ndarray, curves: np.ndarray, color: str, label: str | None) -> None:
    """The median over seeds (the mean dashed), the quartiles shaded dark, the range light."""
    low, q1, median, q3, high = np.quantile(curves, [0.0, 0.25, 0.5, 0.75, 1.0], axis=0)
    axes.fill_between(x, low, high, color=color, alpha=0.15, linewidth=0)
    axes.fill_between(x, q1, q3, color=color, alpha=0.3, linewidth=0)
    axes.plot(x, median, color=color, linewidth=1.2, label=label)
    axes.plot(x, curves.mean(axis=0), color=color, linewidth=0.8, linestyle="--")


def _finish(axes: Axes, xlabel: str) -> None:
    axes.set_yscale("log")
    axes.set_xlabel(xlabel)
    axes.set_ylabel("RMSE: median, mean (dashed), quartiles, range")
    axes.grid(True, which="both", alpha=0.2)
    axes.legend(loc="upper right", fontsize="small")


def _save(figure: Figure, path: Path) -> Path:
    FigureCanvasAgg(figure)
    with files.atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=120, format=path.suffix.lstrip(".") or "png")
    return path
