"""Option types every command shares, so that a seed or a count is checked alike everywhere."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click

F = TypeVar("F", bound=Callable[..., Any])

SEED_LIMIT = 2**64 - 1
"""The largest seed: numpy's generators take any, but a seed is recorded and compared as a
64-bit number, and a larger one would be reduced without a word."""

MAX_SEEDS = 100_000
"""The most seeds one command trains or runs (each is a network or an episode held at once)."""

MAX_WORKERS = 1024
"""The most worker processes one command starts."""

class Seed(click.IntRange):
    """A seed: a whole number from 0 to 2**64 - 1."""

    name = "seed"

    def __init__(self) -> None:
        super().__init__(0, SEED_LIMIT)

    def get_metavar(self, param: click.Parameter, ctx: click.Context | None = None) -> str:
        return "SEED"

    def _describe_range(self) -> str:
        return "0<=x<2**64"


SEED = Seed()
"""The type of every ``--seed``, ``--first-seed`` and ``--network-seed``: 0 to 2**64 - 1."""


def count(limit: int, minimum: int = 1) -> click.IntRange:
    """The type of a count option (``--seeds``, ``--workers``): ``minimum`` to ``limit``."""
    return click.IntRange(minimum, limit)


def check_seed_span(first: int, n: int, first_option: str = "--first-seed") -> None:
    """Refuse seeds ``first`` … ``first + n - 1`` that pass the largest seed."""
    if first + n - 1 > SEED_LIMIT:
        raise click.BadParameter(
            f"the last seed, {first + n - 1}, is more than {SEED_LIMIT} (2**64 - 1)",
            param_hint=f"'{first_option}'",
        )


class FiniteFloatRange(click.FloatRange):
    """``click.FloatRange`` that also refuses NaN and infinity (NaN passes every comparison
    a range makes)."""

    name = "finite float range"

    def convert(
        self, value: object, param: click.Parameter | None, ctx: click.Context | None
    ) -> float:
        number = super().convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number", param, ctx)
        return number


FRACTION = FiniteFloatRange(0.0, 1.0)
"""The type of an option that is a share or a threshold: 0 to 1."""


FIGURE_SUFFIXES = (".png", ".svg", ".pdf")
"""The formats a figure is written in, chosen by the file's suffix."""


class FigureFile(click.Path):
    """A figure's file name: its suffix says the format, one of ``FIGURE_SUFFIXES``."""

    def __init__(self) -> None:
        super().__init__(dir_okay=False, path_type=Path)

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        path = super().convert(value, param, ctx)
        if Path(path).suffix.lower() not in FIGURE_SUFFIXES:
            self.fail(
                f"{str(value)!r} does not end in {', '.join(FIGURE_SUFFIXES)} (the format)",
                param,
                ctx,
            )
        return path


def figures_option(dest: str, *, old: str, **settings: Any) -> Callable[[F], F]:
    """``--figures DIR`` (a directory of figures) or ``--figure FILE`` (one), by the name of
    ``dest``'s type; ``old`` is the option's former name, still read, not shown."""
    flag = "--figure" if isinstance(settings.get("type"), FigureFile) else "--figures"

    def decorate(command: F) -> F:
        command = click.option(old, dest, hidden=True, **settings)(command)
        return click.option(flag, dest, **settings)(command)

    return decorate
