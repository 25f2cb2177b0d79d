"""What every subcommand shares: lexicon paths, output formats, and turning errors into exits."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import click
import click.shell_completion

from groundwork import files
from groundwork.cli.options import NonEmptyPath
from groundwork.errors import GroundworkError, OutputError
from groundwork.extras import extra_for
from kb.errors import LexiconError
from kb.load import load
from kb.starter import STARTER_NAME
from sim.names import MOTOR_PROGRAM_NAMES

if TYPE_CHECKING:
    from kb.knowledge import KnowledgeBase

F = TypeVar("F", bound=Callable[..., Any])


def _said_when_defaulted(
    ctx: click.Context, param: click.Parameter, paths: tuple[Path, ...]
) -> tuple[Path, ...]:
    """With no PATH a command uses the paper's lexicon: said once on stderr where a lexicon of
    the user's own (what ``kb init`` writes) sits in the current directory, unread."""
    if not paths and Path(STARTER_NAME).is_file() and not ctx.resilient_parsing:
        click.echo(
            f"kb: no PATH given, so the paper's lexicon is used; for yours, add {STARTER_NAME} "
            f"to the command (kb {ctx.info_name} ... {STARTER_NAME})",
            err=True,
        )
    return paths


paths_argument = click.argument(
    "paths",
    nargs=-1,
    type=NonEmptyPath(),
    metavar="[PATH]...",
    callback=_said_when_defaulted,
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


def complete_word(
    ctx: click.Context, param: click.Parameter, incomplete: str
) -> list[click.shell_completion.CompletionItem]:
    """Shell completion of a word name, from the paper's lexicon.

    The shell hands click only the words before the cursor, and a command's WORD comes before
    its lexicon paths, so the lexicon named on the line is not known yet.
    """
    base = load()
    prefix = incomplete.upper()
    return [
        click.shell_completion.CompletionItem(name)
        for name in base.names
        if name.startswith(prefix)
    ]


word_argument = click.argument("word", shell_complete=complete_word)
"""A word of the lexicon, completed by the shell from the lexicon's names."""


def write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` whole (``groundwork.files``); a failure is a clean error."""
    files.write_text(path, text)


def load_base(paths: tuple[Path, ...]) -> KnowledgeBase:
    """The knowledge base at ``paths`` (the paper's lexicon if none), motors checked."""
    return load(paths or None, motors=MOTOR_PROGRAM_NAMES)


def echo_json(data: object) -> None:
    """Print ``data`` as JSON; NaN or infinity is an error, never invalid JSON on stdout."""
    try:
        text = json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False)
    except ValueError:
        raise OutputError("standard output", "the data holds NaN or infinity") from None
    click.echo(text)


CLI_HINTS: dict[str, str] = {
    "groundwork.errors:OutputExistsError": "pass --force to replace it",
    "sim.errors:DisplayError": "run without --gui",
    "kb.errors:LexiconError": "fix them (kb validate lists them all)",
    "kb.errors:ExpansionTooLongError": "kb expand WORD --limit N shows a part of it",
    "kb.errors:UnknownWordError": "give the lexicon that defines it as PATH (with no PATH, "
    "commands use the paper's lexicon)",
    "net.errors:SeedChoiceError": "pass --network-seed",
    "net.errors:MissingCheckpointError": "kb train --out DIR writes one (--objects FILE adds the"
    " perceptual pathway)",
}
"""What the command line adds to a library error (``module:class`` -> the hint naming the option
that helps; the libraries never name options). Classes are named, not imported, so that
rendering an error imports nothing."""

ERROR_PREFIX = "kb: error: "
"""The one prefix of every error the command prints (usage errors also show the usage line)."""


def hint_for(error: GroundworkError) -> str | None:
    """The command-line hint for ``error``, from the closest class in ``CLI_HINTS``."""
    for cls in type(error).__mro__:
        hint = CLI_HINTS.get(f"{cls.__module__}:{cls.__qualname__}")
        if hint is not None:
            return hint
    return None


def fail(message: str, exit_code: int, hint: str | None = None) -> click.exceptions.Exit:
    """Print ``message`` (and ``hint``) the one way errors look, and the exit to raise."""
    click.echo(f"{ERROR_PREFIX}{message}", err=True)
    if hint:
        click.echo(f"kb: hint: {hint}", err=True)
    return click.exceptions.Exit(exit_code)


@contextmanager
def report_errors() -> Iterator[None]:
    """Turn the libraries' errors into a message on stderr and an exit status, never a traceback.

    A lexicon with errors prints every diagnostic (exit 1); a usage error exits 2; every other
    error of groundwork's hierarchy exits with its own ``exit_code``; a package of an extra that
    is not installed names the extra to install (exit 2).
    """
    try:
        yield
    except ModuleNotFoundError as error:
        ctx = click.get_current_context(silent=True)
        command = ctx.invoked_subcommand if ctx is not None else None
        missing = extra_for(error, f"kb {command}" if command else "this command")
        if missing is None:
            raise
        raise fail(str(missing), missing.exit_code) from None
    except LexiconError as error:
        for diagnostic in error.report.errors:
            click.echo(diagnostic.format(), err=True)
        click.echo(error.report.summary(), err=True)
        raise fail("the lexicon has errors", error.exit_code, hint_for(error)) from None
    except GroundworkError as error:
        raise fail(str(error), error.exit_code, hint_for(error)) from None
