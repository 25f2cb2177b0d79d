"""The strict YAML reader shared by lexicons, scenes and configs: hostile and careless input."""

import os

import pytest
from pydantic import BaseModel, ConfigDict

from groundwork.errors import InputError
from groundwork.yamlmodel import load_model, to_python
from groundwork.yamlread import MAX_DEPTH, Kind, Refused, YamlError, fields, parse, parse_lines


class Table(BaseModel):
    model_config = ConfigDict(extra="forbid")
    size: list[float]
    height: float = 0.7


class Scene(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str
    table: Table


def test_yaml_11_booleans_stay_text_and_core_scalars_resolve():
    root, problems = parse("a: NO\nb: on\nc: true\nd: 0x10\ne: 1.5e3\nf: ~\ng: '12'\n")
    assert to_python(root, problems) == {
        "a": "NO", "b": "on", "c": True, "d": 16, "e": 1500.0, "f": None, "g": "12",
    }  # fmt: skip
    assert problems == []


def test_tags_anchors_and_aliases_are_refused_at_their_place():
    root, problems = parse("a: !!null pull\nb: &x [1, 2]\nc: *x\n")
    assert [(p.kind, p.line, p.column) for p in problems] == [
        (Kind.FEATURE, 1, 4),
        (Kind.FEATURE, 2, 4),
        (Kind.FEATURE, 3, 4),
    ]
    assert "'!!null'" in problems[0].message
    assert isinstance(root.items[2][1], Refused)


@pytest.mark.parametrize("depth", [MAX_DEPTH + 1, 100_000])
def test_deep_nesting_is_one_problem_not_a_recursion_error(depth):
    root, problems = parse("[" * depth + "]" * depth)
    assert root is None
    assert len(problems) == 1
    assert "nesting" in problems[0].message


def test_a_key_without_its_colon_is_reported_on_its_own_line_and_the_rest_is_read():
    parsed = parse_lines("words:\n  KEEP GRASP and STOP\n  HOLD: GRASP\n  GIVE: PUSH\n")
    assert [(p.line, p.column) for p in parsed.problems] == [(2, 3)]
    words = parsed.root.items[0][1]
    assert [key.value for key, _ in words.items] == ["KEEP", "HOLD", "GIVE"]


def test_a_section_without_its_colon_is_reported_on_its_line():
    parsed = parse_lines("primitives:\n  GRASP: grasp\nwords\n  KEEP: GRASP\n")
    assert [(p.line, p.column) for p in parsed.problems] == [(3, 1)]
    assert [key.value for key, _ in parsed.root.items] == ["primitives", "words"]


def test_an_unclosed_bracket_points_at_the_bracket():
    _, problems = parse("a: {b: 1\nc: 2\n")
    assert (problems[0].line, problems[0].column) == (1, 4)
    assert "never closed" in problems[0].hint


def test_a_control_character_is_placed_and_the_rest_still_read():
    root, problems = parse("a: 1\nb: x\x07y\nc: 3\n")
    assert [(p.line, p.column) for p in problems] == [(2, 5)]
    assert [key.value for key, _ in root.items] == ["a", "b", "c"]


def test_a_second_document_is_a_problem():
    _, problems = parse("a: 1\n---\nb: 2\n")
    assert [(p.kind, p.line) for p in problems] == [(Kind.SYNTAX, 2)]


def test_fields_report_unknown_repeated_and_non_text_keys():
    root, problems = parse("name: a\nnmae: b\nname: c\n[x]: 1\n")
    items = fields(root, ("name", "size"), "the scene", problems)
    assert [key for key, _, _ in items] == ["name"]
    assert [(p.kind, p.line) for p in problems] == [
        (Kind.UNKNOWN_KEY, 2),
        (Kind.DUPLICATE, 3),
        (Kind.TYPE, 4),
    ]
    assert "did you mean 'name'?" in problems[0].hint
    assert problems[1].notes == ((1, 1, "'name' first given here"),)


def test_load_model_places_every_problem_with_a_did_you_mean(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text("name: lab\ntable:\n  size: [1, wide]\n  heigth: 2\n", encoding="utf-8")
    with pytest.raises(YamlError) as caught:
        load_model(path, Scene)
    lines = str(caught.value).splitlines()
    assert lines[0].startswith(f"{path}:3:13: table.size.1:")
    assert lines[1] == f"{path}:4:3: unknown key 'heigth'"
    assert "did you mean 'height'?" in lines[2]
    assert caught.value.exit_code == 1


def test_load_model_gives_the_model(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text("name: lab\ntable: {size: [1, 2]}\n", encoding="utf-8")
    assert load_model(path, Scene) == Scene(name="lab", table=Table(size=[1, 2]))


def test_load_model_refuses_repeated_keys_and_bad_utf8(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text("name: a\nname: b\ntable: {size: [1]}\n", encoding="utf-8")
    with pytest.raises(YamlError, match=r"scene.yaml:2:1: 'name' is given twice"):
        load_model(path, Scene)
    path.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(YamlError, match=r"scene.yaml:1:10: the file is not UTF-8"):
        load_model(path, Scene)


def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "scene.yaml"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="not a regular file"):
        load_model(fifo, Scene)


def test_a_collection_of_more_items_than_allowed_stops_the_reading_there():
    root, problems = parse("a: 1\nb: [1, 2, 3]\n", max_items=2)
    assert root is None
    assert [(p.kind, p.line, p.column, p.message) for p in problems] == [
        (Kind.LIMIT, 2, 4, "more than 2 items in one list")
    ]
    assert parse("a: 1\nb: [1, 2]\n", max_items=2)[1] == []


def test_a_line_break_only_yaml_sees_before_a_syntax_error_is_counted_as_yaml_counts_it():
    parsed = parse_lines("a: 1\u2028b: 2\nc d\ne: 3\n")
    assert [(p.kind, p.line) for p in parsed.problems] == [(Kind.SYNTAX, 3)]
    assert [key.value for key, _ in parsed.root.items] == ["a", "b", "c", "e"]
