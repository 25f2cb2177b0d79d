"""Where a YAML syntax error really is, what to do, and the line repaired so reading goes on.

libyaml reports a key without its ``:`` on the line after it, a misindented key as a problem of
its neighbour and an unclosed bracket at the end of the file; ``diagnose`` moves each to the
line a person has to change, words it in their terms, and repairs that line when it can (the
colon added, tabs turned to spaces, the odd line indented like its neighbours) so that
``groundwork.yamlread`` can read the rest of the file and report its other problems too.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import yaml


@dataclass(frozen=True, slots=True)
class SyntaxProblem:
    """A syntax error at a 1-based line and column, and that line repaired (None: blank it)."""

    line: int
    column: int
    message: str
    hint: str
    repaired: str | None


def diagnose(error: yaml.MarkedYAMLError, lines: list[str]) -> SyntaxProblem:
    """The problem placed on the line of the mistake, and that line repaired if it can be."""
    context = error.context or ""
    problem = error.problem or ""
    mark = error.problem_mark or error.context_mark
    line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
    what = " ".join(part for part in (context, problem) if part)
    hint = "check the indentation and the quoting around this position"
    if context == "while scanning a simple key" and error.context_mark is not None:
        line, column = error.context_mark.line + 1, error.context_mark.column + 1
    elif problem in ("mapping values are not allowed in this context", "did not find expected key"):
        previous = _previous_content_line(lines, line - 1)
        if previous is not None and ":" not in lines[previous].split(" #")[0]:
            line = previous + 1
            column = _indent(lines[previous]) + 1
            what = ""
        elif (
            previous is not None
            and _indent(lines[previous]) < _indent(lines[line - 1])
            and _has_value(lines[previous])
        ):
            return _misindented(lines, previous, line - 1)
    elif context.startswith("while parsing a flow") and error.context_mark is not None:
        line, column = error.context_mark.line + 1, error.context_mark.column + 1
        closing = "}" if "mapping" in context else "]"
        hint = f"this bracket is never closed: add '{closing}', or quote text holding ',' or ':'"
    text = lines[line - 1] if line <= len(lines) else ""
    repaired = None
    if text[column - 1 : column] == "\t" or "\t" in text[: len(text) - len(text.lstrip())]:
        hint = "YAML does not allow tabs for indentation: indent with spaces"
        repaired = text.replace("\t", "  ")
    elif "expected a single document" in what:
        hint = "the file holds one YAML document: remove the second '---'"
    elif not what or context == "while scanning a simple key":
        what = "this line has no ':' after its key"
        hint = "write the key, a colon and a space, then the value: KEY: value"
        repaired = _add_colon(text)
    return SyntaxProblem(line, column, f"not valid YAML: {what}", hint, repaired)


def _indent(text: str) -> int:
    return len(text) - len(text.lstrip(" "))


def _has_value(text: str) -> bool:
    """Whether a ``key: value`` line gives its value on the line (nothing can nest under it)."""
    _, colon, value = text.split(" #")[0].partition(": ")
    return bool(colon and value.strip() and value.strip()[0] not in "|>")


def _misindented(lines: list[str], previous: int, index: int) -> SyntaxProblem:
    """A line indented deeper than the ``key: value`` above it, which nothing can be under.

    When the line before that one is indented as deep as this one, the odd one out is the
    line above (a key at column 0 in the middle of a section): it is the mistake, and it is
    repaired by indenting it like its neighbours; otherwise this line is, and is dedented.
    """
    before = _previous_content_line(lines, previous)
    depth = _indent(lines[index])
    if before is not None and _indent(lines[before]) == depth:
        text = lines[previous]
        message = "not valid YAML: this line is indented less than the lines around it"
        hint = f"indent it by {depth} spaces like the lines around it, or the lines after it less"
        repaired = " " * depth + text.lstrip(" ")
        return SyntaxProblem(previous + 1, _indent(text) + 1, message, hint, repaired)
    text = lines[index]
    message = "not valid YAML: this line is indented more than the key above it, which has a value"
    hint = "indent it like the line above, or give the line above no value to nest it under"
    repaired = " " * _indent(lines[previous]) + text.lstrip(" ")
    return SyntaxProblem(index + 1, depth + 1, message, hint, repaired)


def _previous_content_line(lines: list[str], index: int) -> int | None:
    """The index of the last line before ``index`` that is neither blank nor a comment."""
    for previous in range(index - 1, -1, -1):
        stripped = lines[previous].strip()
        if stripped and not stripped.startswith("#"):
            return previous
    return None


def _add_colon(text: str) -> str | None:
    """``KEY rest`` as ``KEY: rest`` (what a key without its colon almost always meant)."""
    match = re.match(r"^(\s*)([^\s:#]+)(\s*)(.*)$", text)
    if not match:
        return None
    indent, key, _, rest = match.groups()
    return f"{indent}{key}: {rest}" if rest else f"{indent}{key}:"
