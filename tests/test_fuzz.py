"""Fuzzing: whatever bytes a user or an attacker hands us, the only exceptions are our own.

Lexicons, scenes, configs, checkpoints and WordNet database files are generated (from their
own structure, with hostile values mixed in) and read; reading either succeeds or raises a
``GroundworkError`` subclass, which the command line shows as one clean error. Any other
exception (a ``KeyError``, ``RecursionError``, ``OverflowError``, a safetensors panic) fails.
"""

import contextlib
import hashlib
import json
import os
import random
import string
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kb
import net
from groundwork.errors import GroundworkError
from sim.scene import load_scene

FUZZ = settings(
    max_examples=int(os.environ.get("GROUNDWORK_FUZZ_EXAMPLES", "60")),
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
"""60 examples per format in the fast set; benchmarks/bench_hostile.py asks for many more."""

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.sampled_from([0, -1, 1e300, -1e-300, 0.05, 0.5]),
)
TEXT = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=12) | st.sampled_from(
    ["~", "null", "NO", "!!null x", "*a", "&a x", "\x00", "..", "GRASP"]
)
LEAVES = NUMBERS | TEXT | st.booleans() | st.none()


def _values(keys: list[str]) -> st.SearchStrategy:
    """Nested data whose keys are mostly the format's own (so the deep checks are reached)."""
    key = st.sampled_from(keys) | TEXT
    return st.recursive(
        LEAVES,
        lambda inner: st.lists(inner, max_size=5) | st.dictionaries(key, inner, max_size=6),
        max_leaves=25,
    )


def _documents(keys: list[str]) -> st.SearchStrategy[str]:
    """YAML text: dumped structures, sometimes cut or spliced with hostile fragments."""
    dumped = _values(keys).map(lambda data: yaml.safe_dump(data, allow_unicode=True))
    fragments = st.sampled_from(
        [
            "\n  dup: 1\n  dup: 2\n",
            "!!python/object:os.system x",
            "[" * 80,
            "\t",
            "\xff",
            "? |\n a\n: 1",
        ]
    )
    spliced = st.tuples(dumped, st.integers(0, 200), fragments).map(
        lambda t: t[0][: t[1]] + t[2] + t[0][t[1] :]
    )
    return st.one_of(dumped, spliced, st.text(max_size=200))


def _write(directory: Path, name: str, text: str) -> Path:
    path = directory / name
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    return path


SCENE_KEYS = [
    "table",
    "object",
    "height",
    "near_edge",
    "size",
    "thickness",
    "shape",
    "mass",
    "colour",
    "friction",
    "region",
    "position",
    "x",
    "y",
    "viewer",
]
CONFIG_KEYS = list(net.TrainingConfig.model_fields)
LEXICON_KEYS = [
    "name",
    "description",
    "primitives",
    "words",
    "motor",
    "gloss",
    "is",
    "GRASP",
    "STOP",
    "KEEP",
    "PUSH",
    "and",
]


@contextlib.contextmanager
def check_only_our_errors() -> Iterator[None]:
    """Let the block fail only with one of groundwork's errors, shown with exit status 1 or 2;
    any other exception fails the test."""
    try:
        yield
    except GroundworkError as error:
        assert error.exit_code in (1, 2), error
        assert str(error), "an error without a message"


@FUZZ
@given(text=_documents(SCENE_KEYS))
def test_scenes_raise_only_our_errors(text):
    with tempfile.TemporaryDirectory() as folder, check_only_our_errors():
        load_scene(_write(Path(folder), "scene.yaml", text))


@FUZZ
@given(text=_documents(CONFIG_KEYS))
def test_configs_raise_only_our_errors(text):
    with tempfile.TemporaryDirectory() as folder, check_only_our_errors():
        net.load_config(_write(Path(folder), "config.yaml", text))


@FUZZ
@given(text=_documents(LEXICON_KEYS))
def test_lexicons_raise_only_our_errors(text):
    with tempfile.TemporaryDirectory() as folder, check_only_our_errors():
        kb.load([_write(Path(folder), "lexicon.yaml", text)])


@FUZZ
@given(
    lines=st.lists(
        st.text(alphabet=string.ascii_letters + string.digits + " _|@;\"'.-\x00", max_size=60),
        max_size=8,
    )
)
def test_wordnet_files_raise_only_our_errors(lines):
    from kb.analysis.importers import dictionary_lexicon_text
    from kb.analysis.wordnet import wordnet_dictionary

    with tempfile.TemporaryDirectory() as folder:
        directory = Path(folder)
        for pos in ("noun", "verb", "adj", "adv"):
            (directory / f"index.{pos}").write_text("\n".join(lines), encoding="utf-8")
            (directory / f"data.{pos}").write_text("\n".join(reversed(lines)), encoding="utf-8")
        with check_only_our_errors():
            kb.loads(dictionary_lexicon_text(wordnet_dictionary(directory)))


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    directory = tmp_path_factory.mktemp("fuzz") / "checkpoint"
    net.save_checkpoint(net.train(kb.load(), net.TrainingConfig(iterations=200), [0]), directory)
    return directory


def _reseal(directory: Path) -> None:
    names = sorted(p.name for p in directory.iterdir() if p.name != "manifest.json")
    hashes = {n: hashlib.sha256((directory / n).read_bytes()).hexdigest() for n in names}
    (directory / "manifest.json").write_text(json.dumps({"kind": "checkpoint", "files": hashes}))


@FUZZ
@given(
    target=st.sampled_from(["seed-0.json", "seed-0.safetensors"]),
    edits=st.lists(st.tuples(st.integers(0, 10**6), st.binary(min_size=0, max_size=9)), max_size=4),
    cut=st.none() | st.integers(0, 10**6),
    reseal=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
)
def test_checkpoints_raise_only_our_errors(checkpoint, target, edits, cut, reseal, seed):
    """Bytes overwritten, inserted or cut anywhere in either file, the manifest made to agree
    or not, and (for the JSON) the weights' hash made to agree too: the crafter's best try."""
    import shutil

    base = kb.load()
    with tempfile.TemporaryDirectory() as folder:
        copy = Path(folder) / "copy"
        shutil.copytree(checkpoint, copy)
        path = copy / target
        data = bytearray(path.read_bytes())
        for at, chunk in edits:
            at %= len(data) + 1
            data[at : at + random.Random(seed).randint(0, len(chunk))] = chunk
        if cut is not None:
            del data[cut % (len(data) + 1) :]
        path.write_bytes(bytes(data))
        if target.endswith(".safetensors") and reseal:
            meta = json.loads((copy / "seed-0.json").read_text())
            meta["weights_sha256"] = hashlib.sha256(bytes(data)).hexdigest()
            (copy / "seed-0.json").write_text(json.dumps(meta))
        if reseal:
            _reseal(copy)
        with check_only_our_errors():
            net.load_checkpoint(copy, base, 0)
