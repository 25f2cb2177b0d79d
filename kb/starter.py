"""``kb init``: a small starter lexicon whose comments explain the format."""

from __future__ import annotations

from pathlib import Path

from groundwork.errors import OutputExistsError
from groundwork.files import write_text
from kb.load import shipped_schema

STARTER_NAME = "lexicon.yaml"
SCHEMA_NAME = "lexicon.schema.json"

STARTER = f"# yaml-language-server: $schema={SCHEMA_NAME}\n" + """\
# A lexicon: the words a robot learns, each grounded in its motor programs.
# Check it with `kb validate lexicon.yaml`; its curriculum: `kb levels lexicon.yaml`; a word:
# `kb expand WORD lexicon.yaml` (with no file named, kb commands use the paper's lexicon).
# The first line names the JSON Schema written beside this file, so that editors with the YAML
# language server check and complete it as you type (`kb lsp` checks everything kb validate does).
#
# Word names are upper case (letters, digits and _, starting with a letter). Every file may
# give a name and a one-line description of itself.
name: my-lexicon
description: A starter lexicon; replace these words with your own.

# Primitives are grounded directly: each names the robot's motor program that performs it
# (`kb validate` says which programs the robot has). The short form is NAME: program; the
# long form adds a gloss, a note for people: NAME: {motor: program, gloss: ...}.
primitives:
  GRASP:   {motor: grasp, gloss: close the hand around the object}
  RELEASE: {motor: release, gloss: open the hand}
  PUSH:    push
  PULL:    pull
  STOP:    stop
  SMILE:   smile

# Defined words are grounded through other words: a description lists, in the order the
# robot runs them, the words a word is made of, joined by 'and' (or as a list [A, B]).
# A word's level is one more than the highest level in its description: these two are at
# level 1 (HG1), made of primitives only (level 0, BG).
words:
  KEEP: GRASP and STOP
  GIVE: {is: GRASP and PUSH and RELEASE, gloss: take the object and hand it away}
  # A word may use other defined words, at any depth (no cycles): TAKE is at level 2 (HG2).
  TAKE: [PULL, KEEP, SMILE]
"""
"""The starter lexicon's text (``kb validate`` finds no problem in it)."""


def write_starter(directory: Path, *, force: bool = False) -> Path:
    """Write the starter lexicon into ``directory`` (made if needed), with the lexicon's JSON
    Schema beside it (its first line names it), and return the lexicon's path.

    Raises ``OutputExistsError`` if either file exists and ``force`` is False.
    """
    path = Path(directory) / STARTER_NAME
    schema = Path(directory) / SCHEMA_NAME
    for target, what in ((path, "lexicon"), (schema, "schema")):
        if target.exists() and not force:
            raise OutputExistsError(target, what)
    write_text(schema, shipped_schema("lexicon").read_text(encoding="utf-8"))
    return write_text(path, STARTER)
