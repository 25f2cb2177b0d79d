"""Re-reading only the edited entries (kb.reread) gives what reading the whole file gives."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kb.reread
from kb.load import check_parsed
from kb.reread import reparse
from kb.source import ParsedFile, parse_text

FILE = "lexicon.yaml"

BASE = "\n".join(
    [
        "name: edited",
        "# a comment",
        "primitives:",
        "  GRASP: grasp",
        "  STOP: {motor: stop, gloss: stop it}",
        "  PUSH: push",
        "  LIFT:",
        "    motor: lift",
        "    gloss: up",
        "words:",
        "  HOLD: GRASP and STOP",
        "  KEEP: [HOLD, STOP]",
        "",
        "  # between words",
        "  GIVE: {is: [KEEP, PUSH], gloss: hand it over}",
        "  TAKE:",
        "    is: GRASP and",
        "      LIFT",
        "    gloss: >",
        "      folded",
        "      gloss",
        "  DROP: HOLD and LIFT",
        "description: words to edit",
        "",
    ]
)

LINES = [
    "  NEW: GRASP and STOP",
    "  HOLD: GRASP and STOP",  # a second definition
    "  BAD: OOPS and GRASP",
    "  LOOP: LOOP",
    "  lower: GRASP",
    "  EMPTY: []",
    "  NOIS: {gloss: g}",
    "  ODD: GRASP, STOP",
    "  TAG: !!str GRASP",
    "  ANCHOR: &a GRASP",
    "  ALIAS: *a",
    "  BLOCK: |",
    "    GRASP and",
    "  QUOTE: 'GRASP and",
    "    STOP'",
    "  OPEN: [GRASP,",
    "  FLOW: {is: GRASP, glos: x}",
    "  MOTOR: levitate",
    "    is: STOP",
    "    gloss: indented",
    "   MISALIGNED: GRASP",
    "NAME: GRASP",
    "words:",
    "primitives:",
    "  <<: {A: B}",
    "  ? [A]",
    "  : GRASP",
    "...",
    "---",
    "# comment",
    "",
    "\tTAB: GRASP",
    "  KEY GRASP",
    "  STOP: stop",
]
CHARACTERS = [*" :-#'\"{}[],|>&*!\tAaZ_9\r\u2028", " and ", "GRASP", "\n", "\n  ", "..."]


@st.composite
def edits(draw: st.DrawFn) -> list[tuple[str, int, int, str]]:
    """A few edits as an editor makes them: a line typed over, inserted or deleted, a
    character typed or deleted."""
    return draw(
        st.lists(
            st.tuples(
                st.sampled_from(["replace", "insert", "delete", "type", "erase"]),
                st.integers(min_value=0, max_value=40),
                st.integers(min_value=0, max_value=40),
                st.sampled_from(LINES + CHARACTERS),
            ),
            min_size=1,
            max_size=8,
        )
    )


def apply(text: str, edit: tuple[str, int, int, str]) -> str:
    action, row, column, what = edit
    lines = text.split("\n")
    row %= len(lines)
    line = lines[row]
    column %= len(line) + 1
    if action == "replace":
        lines[row] = what
    elif action == "insert":
        lines.insert(row, what)
    elif action == "delete" and len(lines) > 1:
        del lines[row]
    elif action == "type":
        lines[row] = line[:column] + what + line[column:]
    elif action == "erase":
        lines[row] = line[:column] + line[column + len(what) :]
    return "\n".join(lines)


def assert_same(incremental: ParsedFile, full: ParsedFile) -> None:
    assert incremental.words == full.words
    assert list(incremental.declared.items()) == list(full.declared.items())
    # in the order of the report (a full read lists the YAML reader's problems first)
    assert sorted(incremental.diagnostics, key=_order) == sorted(full.diagnostics, key=_order)
    assert incremental.source == full.source
    assert incremental.outline == full.outline
    assert check_parsed([incremental]).report == check_parsed([full]).report


def _order(diagnostic):
    at = diagnostic.position
    return at.line, at.column, diagnostic.code, diagnostic.message


@settings(max_examples=400, deadline=None, derandomize=True)
@given(edits())
def test_random_edits_reparsed_entry_by_entry_match_a_full_read(steps):
    text = BASE
    parsed = parse_text(text, FILE, outline=True)
    for edit in steps:
        edited = apply(text, edit)
        parsed = reparse(parsed, text, edited)
        assert_same(parsed, parse_text(edited, FILE, outline=True))
        text = edited


def _no_full_read(*args, **kwargs):
    raise AssertionError("the whole file was read again")


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("  HOLD: GRASP and STOP", "  HOLD: GRASP and STOPP"),  # a line typed over
        ("  KEEP: [HOLD, STOP]", "  KEEP: [HOLD, STOP]\n  MORE: KEEP"),  # a line added
        ("  KEEP: [HOLD, STOP]\n", ""),  # a line deleted
        ("  DROP: HOLD and LIFT", "  DROP: HOLD and LIFT\n  LAST: DROP"),  # the section grows
        ("    is: GRASP and", "    is: PUSH and"),  # inside an entry of several lines
    ],
)
def test_an_edit_inside_the_entries_reads_only_them(monkeypatch, old, new):
    before = parse_text(BASE, FILE, outline=True)
    edited = BASE.replace(old, new)
    monkeypatch.setattr(kb.reread, "parse_text", _no_full_read)
    after = reparse(before, BASE, edited)
    assert before.words[0] is after.words[0]  # an entry above the edit: kept, not read again
    monkeypatch.undo()
    assert_same(after, parse_text(edited, FILE, outline=True))


@pytest.mark.parametrize(
    "new",
    [
        "  DROP: HOLD and LIFT\n...",  # the document ends: what follows is a second one
        "  DROP: HOLD and LIFT\n---",
        "  DROP: HOLD and LIFT\n%YAML 1.1",
        "  DROP: HOLD and LIFT\r",
        "  DROP: HOLD and LIFT\u2028  MORE: DROP",  # a line break only YAML sees
        "  DROP: 'HOLD and LIFT",  # a quote left open swallows the lines below
        "  DROP: [HOLD, LIFT",
        "  DROP: HOLD and LIFT\n  MORE: |",  # the section's last entry, a block scalar
        "  DROP:\n   HOLD: LIFT",
    ],
)
def test_an_edit_that_changes_more_than_its_entries_is_read_as_a_full_read_reads_it(new):
    edited = BASE.replace("  DROP: HOLD and LIFT", new)
    assert_same(
        reparse(parse_text(BASE, FILE, outline=True), BASE, edited),
        parse_text(edited, FILE, outline=True),
    )


def test_a_word_below_an_added_line_moves_down_with_its_diagnostics():
    text = BASE.replace("HOLD and LIFT", "HOLD and LIFTT")
    before = parse_text(text, FILE, outline=True)
    after = reparse(before, text, text.replace("  HOLD: GRASP", "  NEW: GRASP\n  HOLD: GRASP"))
    (undefined,) = [d for d in check_parsed([after]).report.diagnostics if d.code == "E004"]
    assert (undefined.position.line, undefined.position.column) == (23, 18)
    assert after.words[-1].name == "DROP" and after.words[-1].line == 23


def test_a_block_description_ending_in_and_is_reported_on_its_own_line():
    parsed = parse_text(
        "primitives: {GRASP: grasp}\nwords:\n  A: |\n    GRASP and\n  B: GRASP\n", FILE
    )
    (problem,) = [d for d in parsed.diagnostics if d.code == "E013"]
    assert (problem.position.line, problem.position.column) == (3, 6)
