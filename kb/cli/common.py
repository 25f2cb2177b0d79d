"""What every subcommand shares: lexicon paths, output formats, and turning errors into exits."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

import click

from kb.errors import KbError, LexiconError, UsageError
from kb.knowledge import KnowledgeBase
from kb.load import load
from sim.errors import SimError
from sim.names import MOTOR_PROGRAM_NAMES

F = TypeVar("F", bound=Callable[..., Any])

paths_argument = click.argument(
    "paths", nargs=-1, type=click.Path(path_type=Path), metavar="[PATH]..."
)


def format_option(*choices: str, default: str = "text") -> Callable[[F], F]:
    """``--format`` with the given choices."""
    return click.option(
        "--format",
        "output_format",
        type=click.Choice(choices),
        default=default,
        show_default=True,
        help="Output format.",
    )


quiet_option = click.option("--quiet", "-q", is_flag=True, help="No progress on stderr.")


@contextmanager
def writing(path: Path) -> Iterator[None]:
    """An error writing ``path`` becomes click's clean file error (exit 1), not a traceback."""
    try:
        yield
    except OSError as error:
        raise click.FileError(str(path), error.strerror or str(error)) from None


def write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path``, making its directory; a failure is a clean file error."""
    with writing(path):
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def load_base(paths: tuple[Path, ...]) -> KnowledgeBase:
    """The knowledge base at ``paths`` (the paper's lexicon if none), motors checked."""
    return load(paths or None, motors=MOTOR_PROGRAM_NAMES)


def echo_json(data: object) -> None:
    click.echo(json.dumps(data, indent=2, ensure_ascii=False))


@contextmanager
def report_errors() -> Iterator[None]:
    """Turn the libraries' errors into a message on stderr and an exit status, never a traceback.

    A lexicon with errors prints every diagnostic (exit 1); a usage error exits 2. The robot's
    errors (``sim.errors``) are handled alike: ``sim`` knows nothing of ``kb``.
    """
    try:
        yield
    except LexiconError as error:
        for diagnostic in error.report.errors:
            click.echo(diagnostic.format(), err=True)
        click.echo(error.report.summary(), err=True)
        click.echo("kb: the lexicon has errors; fix them (kb validate lists them)", err=True)
        raise click.exceptions.Exit(1) from None
    except (KbError, SimError) as error:
        if error.exit_code == UsageError.exit_code:
            raise click.UsageError(str(error)) from None
        click.echo(f"kb: error: {error}", err=True)
        raise click.exceptions.Exit(error.exit_code) from None
