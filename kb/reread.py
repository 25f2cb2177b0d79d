"""Re-reading a lexicon file after an edit: only the entries whose lines changed.

An editor changes a line or two of a file of thousands of words. ``reparse`` finds the lines
that changed, the entries of one block section that hold them (and one entry either side), and
reads those lines alone, as the section's entries they are; the words, names and diagnostics of
the other entries are kept (moved down or up by the lines the edit added or removed). What it
gives is what ``parse_text`` gives for the new text: when the edit is not inside the entries of
one section, or their lines do not read cleanly on their own (a syntax error, an entry indented
otherwise, a document marker), the whole text is read again instead.

>>> before = "primitives:\\n  GRASP: grasp\\nwords:\\n  HOLD: GRASP\\n  KEEP: HOLD\\n"
>>> old = parse_text(before, "x.yaml", outline=True)
>>> new = reparse(old, before, before.replace("KEEP: HOLD", "KEEP: HOLD and GRASP"))
>>> new.words[-1].description, new.words[0] is old.words[0]
(('HOLD', 'GRASP'), True)
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import replace

from groundwork.yamlread import MAX_DEPTH, Kind, Mapping, parse
from kb.diagnostics import Diagnostic
from kb.model import Position, Word, WordKind
from kb.source import (
    MAX_WORDS,
    Outline,
    ParsedFile,
    Section,
    Walker,
    declared_names,
    has_hidden_breaks,
    parse_text,
)

_KINDS = {"primitives": WordKind.PRIMITIVE, "words": WordKind.DEFINED}


def reparse(previous: ParsedFile, before: str, after: str) -> ParsedFile:
    """``parse_text(after, ..., outline=True)`` for the file ``previous`` was parsed from,
    as ``before``: the entries an edit touched read again, the others kept."""
    if after == before:
        return previous
    spliced = _splice(previous, before, after)
    return spliced if spliced is not None else parse_text(after, previous.source.path, outline=True)


def _splice(previous: ParsedFile, before: str, after: str) -> ParsedFile | None:
    """The parse of ``after`` from ``previous`` and the edited entries read again; None when
    the edit is not one that can be read entry by entry."""
    outline = previous.outline
    if outline is None:
        return None
    old, new = before.split("\n"), after.split("\n")
    if len(old) != outline.line_count:
        return None
    first, last = _changed(old, new)  # 1-based lines of ``before``; last < first: an insertion
    found = next(
        (
            (number, section)
            for number, section in enumerate(outline.sections)
            if section.lines[0] <= first and last < section.end
        ),
        None,
    )
    if found is None:
        return None
    number, section = found
    start = max(bisect_right(section.lines, first) - 2, 0)  # one entry before the first touched
    stop = min(bisect_right(section.lines, max(first, last)) + 1, len(section.lines))
    top = section.lines[start]
    bottom = section.lines[stop] if stop < len(section.lines) else section.end  # exclusive
    shift = len(new) - len(old)
    chunk = "\n".join(new[top - 1 : bottom - 1 + shift])
    if bottom - 1 + shift < len(new):
        chunk += "\n"  # the line break before the next entry
    if _outside(chunk, section.column):
        return None
    read = _read_entries(previous.source.path, section, top, chunk)
    if read is None:
        return None
    region, lines, names = read
    sections = [
        _moved_section(s, shift) if i > number else s for i, s in enumerate(outline.sections)
    ]
    sections[number] = Section(
        section.name,
        section.column,
        section.lines[:start] + lines + [line + shift for line in section.lines[stop:]],
        section.names[:start] + names + section.names[stop:],
        section.end + shift,
    )
    if not sections[number].lines:
        del sections[number]  # a section left with no entries is empty (null) to YAML
    elif len(sections[number].lines) > MAX_WORDS:
        return None  # the whole file is refused
    declared: dict[str, WordKind] = {}
    for kept in sections:
        kind = _KINDS[kept.name]
        for name in kept.names:
            if name is not None:
                declared.setdefault(name, kind)
    if not declared:
        return None  # the file now defines no words: the whole file says so (W103)
    words = previous.words
    head, tail = bisect_left(words, top, key=_line), bisect_left(words, bottom, key=_line)
    moved = words[tail:] if not shift else [word.moved(shift) for word in words[tail:]]
    diagnostics = [
        _moved_diagnostic(d, shift, bottom) for d in previous.diagnostics if d.position.line < top
    ]
    diagnostics += region.diagnostics
    diagnostics += (
        _moved_diagnostic(d, shift, bottom)
        for d in previous.diagnostics
        if d.position.line >= bottom
    )
    return ParsedFile(
        source=previous.source,
        words=[*words[:head], *region.words, *moved],
        declared=declared,
        diagnostics=diagnostics,
        outline=Outline(len(new), sections),
    )


def _line(word: Word) -> int:
    return word.line


def _changed(old: list[str], new: list[str]) -> tuple[int, int]:
    """The first and last line of ``old`` that ``new`` changes (1-based; the last is one
    before the first when lines are only inserted, before the first)."""
    prefix = 0
    for line, other in zip(old, new, strict=False):
        if line != other:
            break
        prefix += 1
    suffix = 0
    most = min(len(old), len(new)) - prefix
    while suffix < most and old[-1 - suffix] == new[-1 - suffix]:
        suffix += 1
    return prefix + 1, len(old) - suffix


def _outside(chunk: str, column: int) -> bool:
    """Whether some line of ``chunk`` may be read as more than an entry of the section: one
    indented less than its entries (a key of the top level, a document marker, a tag before
    the section's mapping), a line break ``split("\\n")`` does not count, a byte order mark.
    The other lines are as they were, when the file had none of these."""
    if "\r" in chunk or "\ufeff" in chunk or has_hidden_breaks(chunk):
        return True
    for line in chunk.split("\n"):
        text = line.lstrip(" ")
        if text and text[0] != "#" and len(line) - len(text) < column - 1:
            return True
    return False


def _read_entries(
    file: str, section: Section, top: int, chunk: str
) -> tuple[ParsedFile, list[int], list[str | None]] | None:
    """The entries of ``chunk``, the lines of a section from line ``top``: their words and
    diagnostics, the line of each and the name it declares; None unless the lines read
    cleanly as entries of the section (the same nesting, no syntax error, the same column)."""
    # the lines before are blank to YAML: every node keeps its line; the section's mapping
    # is one level down in the file, so the chunk may nest one level less
    root, problems = parse("\n" * (top - 1) + chunk, max_depth=MAX_DEPTH - 1)
    if any(problem.kind is Kind.SYNTAX for problem in problems) or (root is None and problems):
        return None
    walker = Walker(file)
    if root is None:
        return walker.parsed, [], []
    if not isinstance(root, Mapping) or root.flow:
        return None
    if any(key.column != section.column for key, _ in root.items):
        return None
    lines = [key.line for key, _ in root.items]
    names = declared_names(root)
    walker.problems(problems)
    walker.read_section(root, section.name)
    walker.parsed.words.extend(walker.words())
    return walker.parsed, lines, names


def _moved_section(section: Section, shift: int) -> Section:
    return replace(section, lines=[line + shift for line in section.lines], end=section.end + shift)


def _moved_diagnostic(diagnostic: Diagnostic, shift: int, bottom: int) -> Diagnostic:
    """The diagnostic with what it points at from line ``bottom`` on moved by ``shift`` lines
    (its notes too: a key given twice in the top level points back at the first)."""
    if not shift:
        return diagnostic
    at = _moved_position(diagnostic.position, shift, bottom)
    notes = tuple(
        note.model_copy(update={"position": _moved_position(note.position, shift, bottom)})
        for note in diagnostic.notes
    )
    return diagnostic.model_copy(update={"position": at, "notes": notes})


def _moved_position(position: Position, shift: int, bottom: int) -> Position:
    if position.line < bottom:
        return position
    return position.model_copy(update={"line": position.line + shift})
