"""Importers: turn a dictionary from elsewhere into a dictionary lexicon, by name.

``kb import NAME`` runs the importer registered as NAME; its own options (``--wordnet-dir``,
``--file``) come from the importer's ``options``. Adding one is a module that defines an
``Importer`` and a line in ``IMPORTERS`` (or an entry point in the ``groundwork.importers``
group, or ``IMPORTERS.register`` at run time).

>>> IMPORTERS.names()[:2]
('wordnet', 'table')
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from groundwork.registry import Registry
from kb.analysis.lexicon_writer import UNPRINTABLE, Entry, Section, lexicon_text

IMPORTERS = Registry(
    "importer",
    {"wordnet": "kb.analysis.wordnet:WORDNET", "table": "kb.analysis.table:TABLE"},
    group="groundwork.importers",
)

MAX_NAME_LENGTH = 1000
"""Longest word name written (YAML keys, ours included, stop at 1024 characters)."""


@dataclass(frozen=True)
class ImportOption:
    """An option of one importer: ``--NAME`` on the command line (underscores as dashes)."""

    name: str
    help: str
    default: object = None
    kind: str = "text"
    """``text``, ``path`` (a file or directory that must exist), ``flag`` or ``choice``."""
    choices: tuple[str, ...] = ()
    required: bool = False


@dataclass(frozen=True)
class Imported:
    """A dictionary ready to write: its entries (name order) and what the import counted."""

    name: str
    description: str
    entries: tuple[Entry, ...]
    counts: Mapping[str, object]
    header: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    """What was skipped or changed so that the file is one our reader accepts."""


@dataclass(frozen=True)
class Importer:
    """How to build a dictionary lexicon from a source: ``run(**options)``."""

    name: str
    summary: str
    run: Callable[..., Imported]
    file_name: str
    """The lexicon file written into the output directory."""
    options: tuple[ImportOption, ...] = field(default=())


def importer(name: str) -> Importer:
    """The importer registered as ``name``; an unknown name lists the known ones."""
    return IMPORTERS.load(name)


def clean_entries(entries: Sequence[Entry]) -> tuple[tuple[Entry, ...], tuple[str, ...]]:
    """``entries`` our own reader accepts: names of at most ``MAX_NAME_LENGTH`` characters
    (longer ones are skipped, and taken out of every definition), glosses without control
    characters (replaced by spaces); one warning per kind of change, with its count."""
    long = {entry.name for entry in entries if len(entry.name) > MAX_NAME_LENGTH}
    cleaned: list[Entry] = []
    glosses = 0
    for entry in entries:
        if entry.name in long:
            continue
        gloss = entry.gloss
        if gloss is not None and UNPRINTABLE.search(gloss):
            gloss = UNPRINTABLE.sub(" ", gloss)
            glosses += 1
        description = tuple(word for word in entry.description if word not in long)
        cleaned.append(Entry(entry.name, description, gloss, entry.motor))
    warnings = []
    if long:
        warnings.append(f"{len(long):,} words skipped: names longer than {MAX_NAME_LENGTH} "
                        "characters")  # fmt: skip
    if glosses:
        warnings.append(f"{glosses:,} glosses had control characters, replaced by spaces")
    return tuple(cleaned), tuple(warnings)


def dictionary_lexicon_text(imported: Imported) -> str:
    """The dictionary lexicon file: words with no definition as primitives with no motor
    program, every other word with its definition; the header and counts as comments."""
    primitives = [entry for entry in imported.entries if entry.is_primitive]
    defined = [entry for entry in imported.entries if not entry.is_primitive]
    counts = [f"  {key}: {value}" for key, value in imported.counts.items()
              if isinstance(value, int)]  # fmt: skip
    return lexicon_text(
        name=imported.name,
        description=imported.description,
        header=[*imported.header, "Counts:", *counts],
        primitives=[Section("no definition: grounded directly", primitives)],
        words=[Section(None, defined)],
    )
