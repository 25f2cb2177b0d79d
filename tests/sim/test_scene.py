"""Scenes as a user writes them: defaults, seeded placement, errors with their line."""

import re

import numpy as np
import pytest

from groundwork.errors import InputError
from groundwork.yamlread import YamlError
from sim import Scene, load_scene
from sim.scene import Region, SceneObject


def test_an_empty_file_is_the_default_scene(scene_file):
    assert load_scene(scene_file("")) == Scene()


def test_a_file_overrides_only_what_it_names(scene_file):
    scene = load_scene(scene_file("object:\n  mass: 0.3\n  colour: [0, 0, 1, 1]\n"))
    assert scene.object is not None
    assert scene.object.mass == 0.3
    assert scene.object.colour == (0, 0, 1, 1)
    assert scene.object.size == SceneObject().size
    assert scene.table == Scene().table


def test_object_null_leaves_the_table_empty(scene_file):
    assert load_scene(scene_file("object: null\n")).object is None


def test_a_bad_value_names_its_field_and_line(scene_file):
    path = scene_file("table:\n  height: 0.55\nobject:\n  shape: cube\n  mass: -1\n")
    with pytest.raises(YamlError) as caught:
        load_scene(path)
    assert str(caught.value).startswith(f"{path}:5:9: object.mass:")


def test_an_unknown_key_is_refused(scene_file):
    with pytest.raises(YamlError, match=r":2:3: unknown key 'mas'\n.*did you mean 'mass'"):
        load_scene(scene_file("object:\n  mas: 1\n"))


def test_bad_yaml_and_missing_file_are_scene_errors(scene_file, tmp_path):
    with pytest.raises(YamlError, match="not valid YAML"):
        load_scene(scene_file("object: [\n"))
    with pytest.raises(InputError, match="no such file"):
        load_scene(tmp_path / "missing.yaml")


def test_a_region_off_the_table_is_refused(scene_file):
    with pytest.raises(YamlError, match="outside the table top"):
        load_scene(scene_file("object:\n  region: {x: [0.0, 0.05], y: [-0.1, 0.1]}\n"))


def test_the_same_seed_places_the_object_at_the_same_spot():
    spec = SceneObject(region=Region(x=(0.2, 0.3), y=(-0.2, -0.1)))
    first = spec.place(np.random.default_rng(5))
    assert first == spec.place(np.random.default_rng(5))
    assert first != spec.place(np.random.default_rng(6))
    assert 0.2 <= first[0] <= 0.3 and -0.2 <= first[1] <= -0.1


def test_a_fixed_position_ignores_the_seed():
    spec = SceneObject(position=(0.25, -0.12))
    assert spec.place(np.random.default_rng(1)) == spec.place(np.random.default_rng(2))


def test_the_simulator_imports_nothing_of_kb():
    import subprocess
    import sys

    code = (
        "import sys, sim, sim.run\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('kb', 'net')))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("table: {size: [1e300, 1e300]}\n", "table.size.0"),
        ("table: {size: [0.5, 0.01]}\n", "table.size.1"),
        ("table: {near_edge: 50}\n", "table.near_edge"),
        ("table: {thickness: 3}\n", "table.thickness"),
        ("object: {mass: .nan}\n", "object.mass"),
        ("object: {friction: .inf}\n", "object.friction"),
        ("object: {colour: [2, 0, 0, 1]}\n", "object.colour.0"),
        ("object: {position: [.nan, 0]}\n", "object.position.0"),
    ],
)
def test_numbers_must_be_finite_and_physical(scene_file, text, field):
    with pytest.raises(YamlError, match=rf":1:\d+: {re.escape(field)}:"):
        load_scene(scene_file(text))


def test_every_problem_is_reported_at_once_with_its_place(scene_file):
    text = "table:\n  height: 0.55\n  height: 0.6\nobject:\n  mas: 0.2\n  size: 9\n"
    with pytest.raises(YamlError) as caught:
        load_scene(scene_file(text))
    message = str(caught.value)
    assert ":3:3: 'height' is given twice" in message
    assert ":5:3: unknown key 'mas'" in message and "did you mean 'mass'?" in message
    assert ":6:9: object.size:" in message


@pytest.mark.parametrize(
    "text",
    ["object: !!python/object:os.system {}\n", "object: &a {mass: 0.2}\ntable: *a\n"],
)
def test_tags_anchors_and_aliases_are_refused(scene_file, text):
    with pytest.raises(YamlError, match="not allowed"):
        load_scene(scene_file(text))


def test_a_fifo_or_a_directory_is_refused_at_once(tmp_path):
    import os

    os.mkfifo(tmp_path / "scene.yaml")
    with pytest.raises(InputError, match="not a regular file"):
        load_scene(tmp_path / "scene.yaml")
    with pytest.raises(InputError, match="is a directory"):
        load_scene(tmp_path)
