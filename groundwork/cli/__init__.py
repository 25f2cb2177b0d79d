"""The ``kb`` command: the one place where the lexicon, the network and the robot meet.

Each subcommand lives in a module of this package and is imported only when it runs, so
``kb validate`` and ``kb --help`` never pay for torch or PyBullet.
"""

from __future__ import annotations

import importlib
import sys

import click

from groundwork import DISTRIBUTION
from groundwork.cli.common import ERROR_PREFIX, report_errors
from groundwork.extras import extra_for, require

COMMANDS: dict[str, tuple[str, str, tuple[str, ...]]] = {
    "validate": ("lexicon:validate", "Find every problem in a lexicon.", ()),
    "levels": ("lexicon:levels", "The curriculum: one line a level.", ()),
    "expand": ("lexicon:expand", "What a word means in primitives.", ()),
    "graph": ("lexicon:graph", "The dependency graph as DOT, Mermaid or JSON.", ()),
    "init": ("lexicon:init", "Write a starter lexicon that explains the format.", ()),
    "lsp": ("lsp:lsp", "A language server for lexicon files (for editors).", ()),
    "schema": ("schema:schema", "The JSON Schema of lexicon, scene, config or objects files.", ()),
    "analyze": ("analysis:analyze", "Grounding depth of a lexicon, or a dictionary's kernel.", ()),
    "import": ("analysis:import_lexicon", "Build a dictionary lexicon (WordNet, a table).", ()),
    "ground": (
        "analysis:ground",
        "Write a dictionary as a lexicon on a grounding set.",
        ("dictionary",),
    ),
    "train": ("network:train", "Train the grounding network on a lexicon.", ("network",)),
    "activate": ("network:activate", "A trained network's output for a word.", ("network",)),
    "replicate": ("network:replicate", "The paper's experiment, over many seeds.", ("network",)),
    "analyze-net": (
        "hidden:analyze_net",
        "Hidden codes of a trained network: where each higher word sits.",
        ("network",),
    ),
    "cache": (
        "cache:cache",
        "Compile the network's kernels ahead, into the user's cache.",
        ("network",),
    ),
    "run": ("robot:run", "Run a word's primitives on the simulated robot.", ("robot",)),
    "evaluate": (
        "evaluate:evaluate",
        "Success rates of words on the robot over seeds.",
        ("robot",),
    ),
    "decide": (
        "decide:decide",
        "Perceive an object, judge it, run ACCEPT or REJECT.",
        ("robot", "network"),
    ),
}
"""Subcommand name -> (``module:attribute`` of its click command in this package, the line
``kb --help`` shows, the extras it always needs). A command whose extra is missing exits 2
naming it, before it is imported; a command that needs an extra only for some options (``kb
analyze --dictionary``, ``kb run --checkpoint``) asks for it there (``groundwork.extras``)."""


class _LazyGroup(click.Group):
    """A group whose subcommands are imported on first use (click's documented lazy pattern)."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in COMMANDS:
            return None
        target, _, extras = COMMANDS[cmd_name]
        require(f"kb {cmd_name}", *extras)
        module, attribute = target.split(":")
        try:
            command = getattr(importlib.import_module(f"groundwork.cli.{module}"), attribute)
        except ModuleNotFoundError as error:  # an extra's package its module imports
            missing = extra_for(error, f"kb {cmd_name}")
            if missing is None:
                raise
            raise missing from None
        assert isinstance(command, click.Command), target
        return command

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """List the subcommands from the table, importing none of them."""
        with formatter.section("Commands"):
            formatter.write_dl([(name, COMMANDS[name][1]) for name in self.list_commands(ctx)])

    def invoke(self, ctx: click.Context) -> object:
        with report_errors():
            return super().invoke(ctx)


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name=DISTRIBUTION)
def cli() -> None:
    """Grounding transfer for cognitive robots (Stramandinoli, Cangelosi & Marocco, 2011).

    With no PATH, commands use the paper's lexicon shipped in lexicon/.
    """


def main() -> None:
    """Entry point of the ``kb`` console script: click's own errors in the one ``kb`` style,
    and a standard output that is closed or cannot be written (a full disk) a clean error."""
    if sys.stdout is None:  # started with its standard output closed (>&-)
        click.echo(f"{ERROR_PREFIX}standard output is closed; give it a file (> FILE)", err=True)
        sys.exit(1)
    try:
        code = cli.main(prog_name="kb", standalone_mode=False)
    except OSError as error:
        if error.filename is not None:  # every file kb writes reports its own errors
            raise
        reason = (error.strerror or str(error)).lower()
        click.echo(f"{ERROR_PREFIX}cannot write standard output: {reason}", err=True)
        code = 1
    except click.exceptions.Exit as exit_:
        code = exit_.exit_code
    except click.UsageError as error:
        if error.ctx is not None:
            click.echo(error.ctx.get_usage(), err=True)
            click.echo(f"Try '{error.ctx.command_path} -h' for help.", err=True)
        click.echo(f"{ERROR_PREFIX}{error.format_message()}", err=True)
        code = error.exit_code
    except click.ClickException as error:
        click.echo(f"{ERROR_PREFIX}{error.format_message()}", err=True)
        code = error.exit_code
    except click.Abort:
        click.echo("kb: interrupted", err=True)
        code = 130
    sys.exit(code if isinstance(code, int) else 0)
