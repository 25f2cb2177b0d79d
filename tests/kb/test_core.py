"""The core install: kb is a library of its own, and the lexicon commands need no extra.

Each test runs in a fresh interpreter where importing the network's, the robot's and the
dictionary analysis's packages raises, as it would in an environment with the core install
only (``pip install groundwork-transfer``); ``benchmarks/bench_core.py`` checks the same in a
real one.
"""

import subprocess
import sys
import textwrap

import pytest

EXTRAS_PACKAGES = ("torch", "numba", "pybullet", "numpy", "scipy", "highspy", "matplotlib",
                   "safetensors", "icub_models", "imageio", "PIL", "ray", "tqdm")  # fmt: skip
"""What the extras bring and the core install lacks."""

BLOCKER = """
import importlib.abc, sys

class Blocked(importlib.abc.MetaPathFinder):
    def __init__(self, names):
        self.names = names
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in self.names:
            raise ModuleNotFoundError(f"No module named {name!r} (blocked)", name=name)
        return None

sys.meta_path.insert(0, Blocked(set(sys.argv[1].split(","))))
del sys.argv[1]
"""


def run_blocked(blocked: tuple[str, ...], code: str, *args: str) -> subprocess.CompletedProcess:
    program = BLOCKER + textwrap.dedent(code)
    return subprocess.run(
        [sys.executable, "-c", program, ",".join(blocked), *args],
        capture_output=True,
        text=True,
        check=False,
    )


KB_CALLS = """
import kb
from kb.analysis.depth import analyze_lexicon
from kb.analysis.report import lexicon_json
from kb.formats import to_sarif
from kb.render import to_dot, to_json, to_mermaid

base = kb.load()
assert [level.name for level in base.levels] == ["BG", "HG1", "HG2"]
assert base.expand("ACCEPT").sequence == ("GRASP", "STOP", "SMILE", "STOP")
assert base.primitive_set("ACCEPT") == ("GRASP", "STOP", "SMILE")
assert base.dependents("GRASP", transitive=True)
assert lexicon_json(analyze_lexicon(base))["words"]
assert "ACCEPT" in to_dot(base) and "ACCEPT" in to_mermaid(base) and to_json(base)["links"]
report = kb.read([kb.default_lexicon()]).report
assert report.ok and to_sarif(report)["runs"]
import pathlib
import tempfile

from kb.load import read

with tempfile.TemporaryDirectory() as folder:
    path = pathlib.Path(folder, "bad.yaml")
    path.write_text("primitives: {GRASP: grasp}\\nwords: {A: B and GRAPS, B: A}\\n")
    codes = sorted(d.code for d in read([path]).report.diagnostics)
assert codes == ["E004", "E008", "W102"], codes
import sys
heavy = sorted(m for m in sys.modules if m.partition(".")[0] in {"net", "sim", "groundwork"}
               and m.startswith(("net", "sim", "groundwork.cli", "groundwork.app")))
assert not heavy, heavy
print("ok")
"""


def test_kb_works_where_net_sim_and_the_extras_cannot_be_imported():
    blocked = (*EXTRAS_PACKAGES, "net", "sim")
    result = run_blocked(blocked, KB_CALLS)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"


CLI = """
import sys
from groundwork.cli import main
sys.argv = ["kb", *sys.argv[1:]]
main()
"""


@pytest.mark.parametrize(
    "args",
    [
        ["validate"],
        ["levels"],
        ["expand", "ACCEPT"],
        ["graph", "--format", "json"],
        ["graph", "--format", "pace"],
        ["analyze", "--format", "json"],
        ["schema", "scene"],
        ["schema", "config", "--path"],
        ["validate", "--objects", "lexicon/objects.yaml"],
    ],
    ids=" ".join,
)
def test_the_lexicon_commands_need_no_extra(args):
    result = run_blocked(EXTRAS_PACKAGES, CLI, *args)
    assert result.returncode == 0, result.stderr
    assert result.stdout


def test_init_and_import_table_need_no_extra(tmp_path):
    table = tmp_path / "dictionary.csv"
    table.write_text("word,definition\nkeep,to hold\nhold,to keep\n", encoding="utf-8")
    imported = run_blocked(EXTRAS_PACKAGES, CLI, "import", "table", "--file", str(table),
                           "--out", str(tmp_path / "out"))  # fmt: skip
    assert imported.returncode == 0, imported.stderr
    started = run_blocked(EXTRAS_PACKAGES, CLI, "init", str(tmp_path / "mine"))
    assert started.returncode == 0, started.stderr
    checked = run_blocked(EXTRAS_PACKAGES, CLI, "validate", str(tmp_path / "mine"))
    assert checked.returncode == 0, checked.stderr


@pytest.mark.parametrize(
    ("args", "extra"),
    [
        (["run", "ACCEPT"], "robot"),
        (["evaluate", "--seeds", "1"], "robot"),
        (["decide", "--object", "HEAVY_BLUE_BLOCK"], "robot"),
        (["train", "--seeds", "1"], "network"),
        (["replicate"], "network"),
        (["activate", "ACCEPT", "--checkpoint", "x"], "network"),
        (["cache", "warm"], "network"),
        (["analyze", "--dictionary", "lexicon/"], "dictionary"),
        (["ground", "--dictionary", "lexicon/", "--lexicon", "x.yaml"], "dictionary"),
    ],
    ids=lambda value: " ".join(value) if isinstance(value, list) else value,
)
def test_a_command_whose_extra_is_missing_exits_2_naming_it(args, extra):
    result = run_blocked(EXTRAS_PACKAGES, CLI, *args)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert f"needs the {extra} extra" in lines[0]
    assert f"pip install 'groundwork-transfer[{extra}]'" in lines[0]
    assert "Traceback" not in result.stderr


def test_the_install_hint_names_our_own_distribution():
    result = run_blocked((), "from groundwork.extras import packages; print(packages('robot'))")
    assert "pybullet" in result.stdout and "icub_models" in result.stdout
    name = "import importlib.metadata as m; print(m.metadata('groundwork-transfer')['Name'])"
    assert run_blocked((), name).stdout.strip() == "groundwork-transfer"
