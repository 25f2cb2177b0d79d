"""Option types every command shares, so that a seed or a count is checked alike everywhere."""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click
from pydantic.fields import FieldInfo

F = TypeVar("F", bound=Callable[..., Any])

SEED_LIMIT = 2**64 - 1
"""The largest seed: numpy's generators take any, but a seed is recorded and compared as a
64-bit number, and a larger one would be reduced without a word."""

MAX_SEEDS = 100_000
"""The most seeds one command trains or runs (each is a network or an episode held at once)."""

MAX_WORKERS = 1024
"""The most worker processes one command starts."""

MAX_CLUTTER = 30
"""The most objects ``kb evaluate --clutter`` adds around the object (the region they are
drawn from holds about a dozen: more are refused with "no room on the table")."""


class NonEmptyPath(click.Path):
    """The type of every path option and argument: click's ``Path`` as a ``pathlib.Path``,
    refusing an empty value (``Path("")`` is the current directory: a command would read or
    write there unasked)."""

    def __init__(self, **settings: Any) -> None:
        super().__init__(path_type=Path, **settings)

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        if value == "":
            self.fail("an empty path names no file or directory: give one.", param, ctx)
        return super().convert(value, param, ctx)


class Count(click.IntRange):
    """A whole number in the digits 0-9, from ``min`` to ``max`` (Python's ``int`` also reads
    other scripts' digits, such as the Arabic-Indic three or a full-width two, and '1_000')."""

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        if isinstance(value, str) and not re.fullmatch(r"\s*[+-]?[0-9]+\s*", value):
            self.fail(f"{value!r} is not a whole number in the digits 0-9.", param, ctx)
        return super().convert(value, param, ctx)


def count(limit: int | None, minimum: int = 1) -> Count:
    """The type of every count option (``--seeds``, ``--workers``, ``--iterations``, a
    search's rounds): ``minimum`` to ``limit`` (None: a count whose size costs no work), one
    message for every command: "Invalid value for '--seeds': 0 is not in the range
    1<=x<=100000."."""
    return Count(minimum, limit)


class Seed(Count):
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


def setting_type(field: FieldInfo) -> click.ParamType | type:
    """The type of the option of a pydantic model's field: a number checked against the
    field's bounds as every count and fraction is (``count``, ``FiniteFloatRange``)."""
    bounds = {
        name: getattr(rule, name)
        for rule in field.metadata
        for name in ("ge", "gt", "le", "lt")
        if hasattr(rule, name)
    }
    if field.annotation is int:
        return count(bounds.get("le"), bounds.get("ge", 0))
    if field.annotation is float:
        return FiniteFloatRange(
            bounds.get("ge", bounds.get("gt")),
            bounds.get("le", bounds.get("lt")),
            min_open="gt" in bounds,
            max_open="lt" in bounds,
        )
    assert field.annotation is not None
    return field.annotation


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
            self.fail(f"{value!r} is not a finite number.", param, ctx)
        return number


FRACTION = FiniteFloatRange(0.0, 1.0)
"""The type of an option that is a share or a threshold: 0 to 1."""


FIGURE_SUFFIXES = (".png", ".svg", ".pdf")
"""The formats a figure is written in, chosen by the file's suffix."""


class FigureFile(NonEmptyPath):
    """A figure's file name: its suffix says the format, one of ``FIGURE_SUFFIXES``."""

    def __init__(self) -> None:
        super().__init__(dir_okay=False)

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        path = super().convert(value, param, ctx)
        if Path(path).suffix.lower() not in FIGURE_SUFFIXES:
            self.fail(
                f"{str(value)!r} does not end in {', '.join(FIGURE_SUFFIXES)} (the format)",
                param,
                ctx,
            )
        return path


class _Required(click.Option):
    """A required option whose former spelling may stand for it: required in its help, the
    requirement checked by ``renamed_option`` once both spellings are read."""

    def get_help_extra(self, ctx: click.Context) -> Any:
        return {**super().get_help_extra(ctx), "required": "required"}


def renamed_option(
    flag: str, old: str, dest: str, *, required: bool = False, **settings: Any
) -> Callable[[F], F]:
    """``flag``, and ``old``, its former spelling: still read so that no script breaks, not
    shown in the help, and said on standard error to be the former name when used."""

    both = f"{old} is the former name of {flag}: give {flag} alone"

    given = f"groundwork.renamed:{old}"  # in ctx.meta: the former spelling was given

    def former(ctx: click.Context, param: click.Parameter, value: Any) -> None:
        if value is None:
            return
        if ctx.get_parameter_source(dest) is click.core.ParameterSource.COMMANDLINE:
            raise click.UsageError(both, ctx)
        click.echo(f"warning: {old} is the former name of {flag}; use {flag}", err=True)
        ctx.meta[given] = True
        ctx.params[dest] = value

    def check(ctx: click.Context, param: click.Parameter, value: Any) -> Any:
        if ctx.meta.get(given):
            if ctx.get_parameter_source(dest) is click.core.ParameterSource.COMMANDLINE:
                raise click.UsageError(both, ctx)
            return ctx.params[dest]
        if required and value is None:
            raise click.MissingParameter(ctx=ctx, param=param)
        return value

    hidden = {key: value for key, value in settings.items() if key != "default"}

    def decorate(command: F) -> F:
        command = click.option(
            old, f"{dest}_former", hidden=True, expose_value=False, callback=former, **hidden
        )(command)
        kind = _Required if required else click.Option
        return click.option(flag, dest, cls=kind, callback=check, **settings)(command)

    return decorate


def figures_option(dest: str, *, old: str, **settings: Any) -> Callable[[F], F]:
    """``--figures DIR`` (a directory of figures) or ``--figure FILE`` (one), by the name of
    ``dest``'s type; ``old`` is the option's former name (``renamed_option``)."""
    flag = "--figure" if isinstance(settings.get("type"), FigureFile) else "--figures"
    return renamed_option(flag, old, dest, **settings)
