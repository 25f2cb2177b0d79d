"""Lexicons of grounded words: YAML files, validated, as a DAG with curriculum levels.

>>> import kb
>>> base = kb.load()  # the paper's lexicon
>>> base.expand("ACCEPT").sequence
('GRASP', 'STOP', 'SMILE', 'STOP')
"""

from kb.diagnostics import CODES, Diagnostic, Note, Report, Severity
from kb.errors import ExpansionTooLongError, KbError, LexiconError, UnknownWordError, UsageError
from kb.expansion import MAX_EXPANSION, Expansion, ExpansionNode
from kb.knowledge import KnowledgeBase, Level, WordStats, level_name
from kb.load import default_lexicon, lexicon_files, load, load_dictionary, loads, read, validate
from kb.model import NAME_PATTERN, Lexicon, Position, Source, Word, WordKind

__all__ = [
    "CODES",
    "MAX_EXPANSION",
    "NAME_PATTERN",
    "Diagnostic",
    "Expansion",
    "ExpansionNode",
    "ExpansionTooLongError",
    "KbError",
    "KnowledgeBase",
    "Level",
    "Lexicon",
    "LexiconError",
    "Note",
    "Position",
    "Report",
    "Severity",
    "Source",
    "UnknownWordError",
    "UsageError",
    "Word",
    "WordKind",
    "WordStats",
    "default_lexicon",
    "level_name",
    "lexicon_files",
    "load",
    "load_dictionary",
    "loads",
    "read",
    "validate",
]
