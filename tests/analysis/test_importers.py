"""Importers by name, the table importer, and every file the analysis commands write read back
by our own reader."""

import json

import pytest

import kb
from groundwork.app.analysis import ground_dictionary, import_dictionary
from groundwork.cli import cli
from groundwork.errors import OutputExistsError, UnknownNameError
from kb.analysis.importers import IMPORTERS, Imported, Importer, ImportOption
from kb.analysis.lexicon_writer import Entry

EGG = "word,definition\negg,laid by a hen\nhen,a bird that lays eggs\nchick,a young hen\nbird,\n"


def echo_dictionary(words: str) -> Imported:
    """An importer of a test module: each word defined by the next, round in a circle."""
    names = words.upper().split(",")
    entries = [Entry(n, (names[(i + 1) % len(names)],)) for i, n in enumerate(names)]
    return Imported("circle", "words in a circle", tuple(entries), {"words": len(entries)})


ECHO = Importer(
    name="circle",
    summary="a circle of words",
    run=echo_dictionary,
    file_name="circle.yaml",
    options=(ImportOption("words", "Comma-separated words.", required=True),),
)


@pytest.fixture
def circle_importer():
    IMPORTERS.register("circle", "tests.analysis.test_importers:ECHO")
    yield
    IMPORTERS._entries.pop("circle")


@pytest.mark.usefixtures("circle_importer")
def test_an_importer_added_from_another_module_is_a_kb_import_command(runner, tmp_path):
    assert "circle" in IMPORTERS.names()
    out = tmp_path / "c"
    result = runner.invoke(cli, ["import", "circle", "--words", "egg,hen", "--out", str(out),
                                 "--format", "json"])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["words"] == 2
    _, graph = kb.load_dictionary([out / "circle.yaml"])
    assert set(graph.edges) == {("HEN", "EGG"), ("EGG", "HEN")}


def test_an_unknown_importer_lists_the_known_ones(runner, tmp_path):
    result = runner.invoke(cli, ["import", "wordnt", "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert "wordnet" in result.output and "table" in result.output
    with pytest.raises(UnknownNameError, match="did you mean 'wordnet'"):
        import_dictionary("wordnt", tmp_path)


def test_a_csv_dictionary_imports_and_grounds(runner, tmp_path):
    table = tmp_path / "egg.csv"
    table.write_text(EGG, encoding="utf-8")
    result = runner.invoke(cli, ["import", "table", "--file", str(table), "--out",
                                 str(tmp_path / "d")])  # fmt: skip
    assert result.exit_code == 0, result.output
    _, graph = kb.load_dictionary([tmp_path / "d" / "dictionary.yaml"])
    assert set(graph.predecessors("HEN")) == {"BIRD", "EGG"}  # "lays eggs": EGG, the plural cut
    assert set(graph.predecessors("CHICK")) == {"HEN"}  # "young" is no word of this dictionary
    grounded = ground_dictionary([tmp_path / "d"], tmp_path / "g.yaml")
    assert set(grounded.analysis.grounding_set.words) == {"BIRD", "EGG"}
    base = kb.load([tmp_path / "g.yaml"], require_motors=False)
    assert {word.name for word in base.primitives} == {"BIRD", "EGG"}


def test_a_table_row_with_too_many_columns_names_its_line(runner, tmp_path):
    table = tmp_path / "bad.tsv"
    table.write_text("egg\tlaid by a hen\nhen\ta bird\textra\n", encoding="utf-8")
    result = runner.invoke(cli, ["import", "table", "--file", str(table), "--out", str(tmp_path)])
    assert result.exit_code == 1 and f"{table}:2" in result.output


def test_kb_ground_refuses_to_overwrite_and_never_copies_a_motor_value_raw(runner, write,
                                                                            tmp_path):  # fmt: skip
    # A dictionary whose motor value would add a word if it were copied into YAML raw.
    dictionary = write(
        'name: hostile\nprimitives:\n  PULL: "pull}\\nwords:\\n  EVIL: [PULL]\\n#"\n'
        "words:\n  EGG: [HEN, PULL]\n  HEN: [EGG]\n",
        "hostile.yaml",
    )
    out = tmp_path / "grounded.yaml"
    out.write_text("mine", encoding="utf-8")
    result = runner.invoke(cli, ["ground", "--dictionary", str(dictionary), "--lexicon", str(out)])
    assert result.exit_code == 2 and "--force" in result.output
    assert out.read_text(encoding="utf-8") == "mine"
    with pytest.raises(OutputExistsError):
        ground_dictionary([dictionary], out)
    result = runner.invoke(cli, ["ground", "--dictionary", str(dictionary), "--lexicon", str(out),
                                 "--force"])  # fmt: skip
    assert result.exit_code == 0, result.output
    lexicon, graph = kb.load_dictionary([out])
    assert "EVIL" not in graph
    assert {word.name: word.motor for word in lexicon.words}["PULL"].startswith("pull}")
