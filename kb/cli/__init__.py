"""The ``kb`` command: the one place where the lexicon, the network and the robot meet.

Each subcommand lives in a module of this package and is imported only when it runs (or when
``kb --help`` lists it), so ``kb validate`` never pays for torch or PyBullet.
"""

from __future__ import annotations

import importlib
import sys

import click

from kb.cli.common import report_errors

COMMANDS: dict[str, str] = {
    "validate": "kb.cli.lexicon:validate",
    "levels": "kb.cli.lexicon:levels",
    "expand": "kb.cli.lexicon:expand",
    "graph": "kb.cli.lexicon:graph",
    "train": "kb.cli.network:train",
    "activate": "kb.cli.network:activate",
    "replicate": "kb.cli.network:replicate",
    "run": "kb.cli.robot:run",
    "analyze": "kb.cli.analysis:analyze",
    "ground": "kb.cli.analysis:ground",
    "import": "kb.cli.analysis:import_lexicon",
}
"""Subcommand name -> ``module:attribute`` of its click command."""


class _LazyGroup(click.Group):
    """A group whose subcommands are imported on first use (click's documented lazy pattern)."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        target = COMMANDS.get(cmd_name)
        if target is None:
            return None
        module, attribute = target.split(":")
        command = getattr(importlib.import_module(module), attribute)
        assert isinstance(command, click.Command), target
        return command

    def invoke(self, ctx: click.Context) -> object:
        with report_errors():
            return super().invoke(ctx)


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="groundwork")
def cli() -> None:
    """Grounding transfer for cognitive robots (Stramandinoli, Cangelosi & Marocco, 2011).

    With no PATH, commands use the paper's lexicon shipped in lexicon/.
    """


def main() -> None:
    """Entry point of the ``kb`` console script."""
    sys.exit(cli.main(prog_name="kb", standalone_mode=True))
