"""Markdown tables of a run's summary (``summarise``): Table I beside the paper, the claim,
retention and fidelity. Strings only; the CLI prints them."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

Summary = Mapping[str, Any]


def markdown(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A markdown table.

    >>> print(markdown(["a", "b"], [["1", "2"]]))
    | a | b |
    |---|---|
    | 1 | 2 |
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def spread(stats: Mapping[str, Any] | None, digits: int = 6) -> str:
    """``mean ± sd`` (just the mean for one seed).

    >>> spread({"mean": 0.0058, "sd": 0.0002})
    '0.005800 ± 0.000200'
    """
    if stats is None:
        return "—"
    if stats["sd"] is None:
        return f"{stats['mean']:.{digits}f}"
    return f"{stats['mean']:.{digits}f} ± {stats['sd']:.{digits}f}"


def table_i(summary: Summary) -> str:
    """The paper's Table I with our mean ± sd over seeds beside its RMSE."""
    n = len(summary["seeds"])
    rows = [
        [
            level["name"],
            str(level["iterations"]),
            f"{level['learning_rate']:g}",
            f"{level['momentum']:g}",
            "—" if level["paper_rmse"] is None else f"{level['paper_rmse']:.6f}",
            spread(level["final_rmse"]),
            f"{level['final_rmse']['median']:.6f}",
        ]
        for level in summary["levels"]
    ]
    header = ["stage", "iterations", "learning rate", "momentum", "paper RMSE"]
    return markdown([*header, f"ours: mean ± sd over {n} seeds", "ours: median"], rows)


def claim_table(summary: Summary) -> str:
    """The paper's claim (error below 0.02 after 5,000 iterations of each stage), per stage."""
    claim = summary["claim"]
    rows = []
    for level in summary["levels"]:
        at = level["below_claim_at_claim_iteration"]
        first = level["first_iteration_below_claim"]
        rows.append(
            [
                level["name"],
                "—" if at is None else _percent(at),
                _percent(level["below_claim_at_end"]),
                "—" if first["median"] is None else f"{first['median']:.0f}",
                str(first["never"]),
                f"{level['final_rmse']['median']:.6f}",
                f"{level['final_rmse']['max']:.6f}",
            ]
        )
    header = [
        "stage",
        f"seeds below {claim['rmse']:g} at {claim['iteration']:,}",
        "at the end",
        "median first iteration below",
        "seeds never below",
        "median final RMSE",
        "worst final RMSE",
    ]
    return markdown(header, rows)


def retention_table(summary: Summary) -> str:
    """RMSE of every level (columns) after every stage (rows): what later stages undo."""
    names = [level["name"] for level in summary["levels"]]
    rows = [
        [f"after {level['name']}"] + [spread(level["retention"].get(name)) for name in names]
        for level in summary["levels"]
    ]
    return markdown(["", *(f"{name} RMSE" for name in names)], rows)


def fidelity_table(summary: Summary) -> str:
    """Fraction of each level's words (columns) grounded exactly after every stage (rows)."""
    names = [level["name"] for level in summary["levels"]]
    rows = [
        [f"after {level['name']}"]
        + [_fraction(level["fidelity"].get(name)) for name in names]
        + [_fraction(level["target_fidelity"])]
        for level in summary["levels"]
    ]
    return markdown(["", *names, "its targets exact"], rows)


def run_text(summary: Summary, setup: str = "") -> str:
    """Table I, the paper's claim, retention and fidelity, each under a heading."""
    claim = summary["claim"]
    after = f" ({setup})" if setup else ""
    return "\n\n".join(
        [
            f"## Table I{after}: final RMSE of each stage over {len(summary['seeds'])} seeds",
            table_i(summary),
            f"## The paper's claim{after}: RMSE below {claim['rmse']:g} after "
            f"{claim['iteration']:,} iterations of each stage",
            claim_table(summary),
            f"## Retention{after}: each level's RMSE after each stage, against its own targets",
            retention_table(summary),
            f"## Fidelity{after}: fraction of words whose outputs above 0.5 are exactly the "
            "primitives of their expansion",
            fidelity_table(summary),
        ]
    )


def comparison_table(summaries: Mapping[str, Summary]) -> str:
    """At the end of the curriculum, each level's RMSE and fidelity under each setup."""
    columns = list(summaries)
    last = {setup: summary["levels"][-1] for setup, summary in summaries.items()}
    names = [level["name"] for level in next(iter(summaries.values()))["levels"]]
    rows = [
        [name]
        + [spread(last[setup]["retention"][name]) for setup in columns]
        + [_fraction(last[setup]["fidelity"][name]) for setup in columns]
        for name in names
    ]
    header = ["level"]
    header += [f"{setup}: RMSE at the end" for setup in columns]
    header += [f"{setup}: fidelity at the end" for setup in columns]
    return markdown(header, rows)


def _percent(value: float) -> str:
    return f"{100 * value:.0f}%"


def _fraction(value: float | None) -> str:
    return "—" if value is None else f"{value:.3f}"
