"""The second hostile corpus (issue 26): what a careless or hostile user, or a newcomer, types.

Every case ends in our own clear error (what, where, what to do) with the status docs/cli.md
gives, or in a correct result; never a traceback, a hang, a silent loss or a wrong success.
Cases that need a file are made in ``tmp_path`` (special files cannot live in git); the few
that need a real process (a closed standard input, a kill) run in a subprocess with a timeout.
"""

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from groundwork.cli import cli

ROOT = Path(__file__).parents[1]
BIG = str(2**64)
QUICK = ["--iterations", "200", "-q"]


def _doubling(levels: int) -> str:
    lines = ["primitives:", "  X0: grasp", "words:"]
    return "\n".join(lines + [f"  X{i}: X{i - 1} and X{i - 1}" for i in range(1, levels + 1)])


def _cycle(n: int) -> str:
    words = [f"  W{i}: W{(i + 1) % n} and G" for i in range(n)]
    return "\n".join(["primitives:", "  G: grasp", "words:", *words]) + "\n"


FILES: dict[str, str | bytes] = {
    "doubling-5000.yaml": _doubling(5000),
    "cycle-1000.yaml": _cycle(1000),
    "hidden-break.yaml": "primitives:\n  GRASP: grasp\n  STOP: stop\nwords:\n"
    "  KEEP: GRASP and STOP\u2028  HOLD: GRASP\n",
    "mass-true.yaml": "object:\n  mass: true\n",
    "mass-quoted.yaml": 'object:\n  mass: "0.1"\n',
    "mass-underscore.yaml": "object:\n  mass: 1_0\n",
    "record-every-huge.yaml": "record_every: 1e30\n",
    "curves-too-long.yaml": "iterations: 10000000\nrecord_every: 1\n",
    "superscript.gr": "²3 1 0\n2\n\n\n",
    "big-field.csv": "word,definition\nEGG," + "x" * 140_000 + "\n",
    "empty.csv": "",
    "header-only.csv": "word,definition\n",
    "form-feed.csv": "\f",
    "unclosed-quote.csv": 'word,definition\nEGG,"laid by a hen\n',
    "breaks.csv": "word,definition\nEGG,laid\u2028by a HEN\x0cBIRD\u0085x\nHEN,a BIRD\nBIRD,\n",
    "quoted-newline.csv": 'word,definition\nEGG,"laid by\na hen"\nHEN,a bird\nBIRD,\n',
    "dictionary.yaml": "words:\n  EGG: [HEN]\n  HEN: [EGG, BIRD]\n  BIRD: [HEN]\n",
    "emoji.csv": "word,definition\nEGG,laid by a hen \U0001f95a\nHEN,a bird\nBIRD,\n",
}


@pytest.fixture
def corpus(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for name, text in FILES.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
    os.mkfifo(tmp_path / "fifo")
    with open(tmp_path / "sparse.yaml", "wb") as sparse:  # 3 GB that cost no disk
        sparse.truncate(3 << 30)
    (tmp_path / "loop.yaml").symlink_to("loop.yaml")
    return tmp_path


# (arguments, exit status, what the message must say); "{x}" is the corpus directory.
CASES = [
    # seeds: one type everywhere, 0 to 2**64 - 1, and the span of --first-seed/--seeds
    (["train", "--first-seed", BIG, *QUICK], 2, "0<=x<2**64"),
    (["train", "--first-seed", str(2**64 - 1), "--seeds", "2", *QUICK], 2, "the last seed"),
    (["replicate", "--first-seed", BIG, "-q"], 2, "0<=x<2**64"),
    (["run", "GRASP", "--seed", BIG], 2, "0<=x<2**64"),
    (["run", "GRASP", "--seed", "-1"], 2, "0<=x<2**64"),
    (["run", "GRASP", "--network-seed", BIG, "--checkpoint", "{x}"], 2, "0<=x<2**64"),
    (["decide", "--seed", "-1"], 2, "0<=x<2**64"),
    (["decide", "--network-seed", "-3"], 2, "0<=x<2**64"),
    (["activate", "GRASP", "--checkpoint", "{x}", "--network-seed", BIG], 2, "0<=x<2**64"),
    (["analyze-net", "{x}", "--network-seed", BIG], 2, "0<=x<2**64"),
    (["analyze", "--dictionary", "--seed", BIG], 2, "0<=x<2**64"),
    # counts and sizes bounded before any work, the limit named
    (["train", "--seeds", "99999999999999999999", "-q"], 2, "1<=x<=100000"),
    (["train", "--seeds", str(10**12), "-q"], 2, "1<=x<=100000"),
    (["replicate", "--seeds", str(10**7), "-q"], 2, "1<=x<=100000"),
    (["train", "--workers", str(10**20), "-q"], 2, "1<=x<=1024"),
    (["train", "--iterations", str(10**12), "-q"], 2, "is not in the range 1<=x<=10000000."),
    (["train", "--config", "curves-too-long.yaml", "-q"], 1, "file: 10,000,000 iterations"),
    (["train", "--record-every", "1", "--iterations", "9999999", "-q"], 2, "record_every"),
    (["train", "--config", "record-every-huge.yaml", "-q"], 1, "record_every: Input should"),
    # numbers that are not numbers
    (["decide", "--threshold", "nan"], 2, "'nan' is not a finite number"),
    (["train", "--threshold", "nan", "-q"], 2, "'--threshold': 'nan' is not a finite number."),
    (["analyze", "--dictionary", "--time-limit", "inf"], 2, "not a finite number"),
    (["run", "GRASP", "--scene", "mass-true.yaml"], 1, "object.mass: Input should be a valid"),
    (["run", "GRASP", "--scene", "mass-quoted.yaml"], 1, "object.mass: Input should be a valid"),
    (["run", "GRASP", "--scene", "mass-underscore.yaml"], 1, "object.mass: Input should be a"),
    # files that are not there (exit 2: a path that does not exist) or not files
    (["run", "GRASP", "--scene", "missing.yaml"], 2, "missing.yaml: no such file"),
    (["train", "--config", "missing.yaml", "-q"], 2, "missing.yaml: no such file"),
    (["train", "--objects", "missing.yaml", "-q"], 2, "missing.yaml: no such file"),
    (["import", "table", "--file", "missing.csv", "--out", "d"], 2, "no such file"),
    (["validate", "loop.yaml"], 1, "too many levels of symbolic links"),
    (["train", "--config", "fifo", "-q"], 1, "is not a regular file"),
    # every file read is bounded before it is read (a sparse 3 GB file costs nothing)
    (["run", "GRASP", "--scene", "sparse.yaml"], 1, "more than the 67,108,864 allowed"),
    (["train", "--config", "sparse.yaml", "-q"], 1, "more than the 67,108,864 allowed"),
    (["train", "--objects", "sparse.yaml", "-q"], 1, "more than the 67,108,864 allowed"),
    (["replicate", "--readings", "sparse.yaml", "-q"], 1, "more than the 67,108,864 allowed"),
    (["import", "table", "--file", "sparse.yaml", "--out", "d"], 1, "more than the 67,108,864"),
    (["validate", "sparse.yaml"], 1, "is 3,221,225,472 bytes, more than the 67,108,864 allowed"),
    # tables
    (["import", "table", "--file", "empty.csv", "--out", "d"], 1, "holds no rows"),
    (["import", "table", "--file", "header-only.csv", "--out", "d"], 1, "holds no rows"),
    (["import", "table", "--file", "form-feed.csv", "--out", "d"], 1, "holds no rows"),
    (["import", "table", "--file", "big-field.csv", "--out", "d"], 1, "big-field.csv:2: field"),
    (["import", "table", "--file", "unclosed-quote.csv", "--out", "d"], 1, "must be closed"),
    (["import", "table", "--file", "breaks.csv", "--delimiter", "ab", "--out", "d"], 2, "'ab'"),
    (["import", "table", "--file", "breaks.csv", "--delimiter", "", "--out", "d"], 2, "''"),
    (["import", "table", "--file", "breaks.csv", "--delimiter", "\n", "--out", "d"], 2, "'\\n'"),
    (["import", "table", "--file", "breaks.csv", "--delimiter", '"', "--out", "d"], 2, "quote"),
    # lexicons
    (["analyze", "doubling-5000.yaml"], 0, "(4,993 more) …, X4998, X4999, X5000 are grounded"),
    (["validate", "cycle-1000.yaml"], 1, "E008 cycle of 1,000 words: W0 -> W1 ->"),
    (["validate", "hidden-break.yaml"], 0, "W104 U+2028 here ends the line for YAML"),
    (["expand", "WIPE"], 2, "(searched lexicon 'stramandinoli2011': "),
    (["analyze", "--dictionary", "superscript.gr"], 1, "the header must be 'n m t'"),
    # outputs: special files, names too long, figures
    (["ground", "--dictionary", "dictionary.yaml", "--lexicon", "fifo"], 2, "fifo exists already"),
    (
        ["ground", "--dictionary", "dictionary.yaml", "--lexicon", "fifo", "--force"],
        1,
        "not a regular",
    ),
    (["analyze", "--dictionary", "dictionary.yaml", "--solution", "fifo"], 2, "exists already"),
    (["analyze", "--dictionary", "dictionary.yaml", "--solution", "fifo", "--force"], 1, "regular"),
    (["init", "fifo"], 1, "cannot write fifo"),
    (
        ["ground", "--dictionary", "dictionary.yaml", "--lexicon", "/dev/null", "--force"],
        1,
        "device",
    ),
    (
        ["analyze", "--dictionary", "dictionary.yaml", "--solution", "/dev/null", "--force"],
        1,
        "device",
    ),
    (["init", "/dev/null"], 1, "cannot write /dev/null"),
    (["train", "--out", "x" * 300, *QUICK], 1, "longer than the"),
    (["import", "table", "--file", "breaks.csv", "--out", "y" * 300], 1, "longer than the"),
    (["analyze-net", "{x}", "--figure", "codes"], 2, "does not end in .png, .svg, .pdf"),
    (["analyze-net", "{x}", "--plot", "codes.txt"], 2, "does not end in .png"),
]


@pytest.mark.parametrize(("args", "status", "message"), CASES, ids=lambda v: str(v)[:60])
def test_a_hostile_command_line_gets_one_clean_error(runner, corpus, args, status, message):
    started = time.perf_counter()
    result = runner.invoke(cli, [arg.format(x=corpus) for arg in args])
    assert result.exit_code == status, result.output
    assert message in result.output
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert time.perf_counter() - started < 60  # bounded before the work: nothing was trained


def test_twenty_thousand_undefined_words_are_all_reported_at_once(runner, tmp_path):
    words = [f"  W{i}: U{i} and G" for i in range(20_000)]
    path = tmp_path / "undefined.yaml"
    path.write_text("\n".join(["primitives:", "  G: grasp", "words:", *words]) + "\n")
    started = time.perf_counter()
    result = runner.invoke(cli, ["validate", "--format", "json", str(path)])
    assert time.perf_counter() - started < 60  # was 35 s of did-you-mean for 20,000 words
    report = json.loads(result.stdout)
    assert report["errors"] == 20_000
    assert report["diagnostics"][0]["hint"] == "did you mean 'W0'?"
    assert report["diagnostics"][-1]["hint"] == "define U19999 under primitives: or words:"


def test_a_refused_output_leaves_nothing_behind(runner, corpus):
    before = sorted(p.name for p in corpus.iterdir())
    for args, status, _ in CASES:
        if status:
            runner.invoke(cli, [arg.format(x=corpus) for arg in args])
    assert sorted(p.name for p in corpus.iterdir()) == before
    assert (corpus / "fifo").is_fifo()


def _import(runner, corpus: Path, table: str) -> str:
    result = runner.invoke(cli, ["import", "table", "--file", table, "--out", "out"])
    assert result.exit_code == 0, result.output
    return (corpus / "out" / "dictionary.yaml").read_text(encoding="utf-8")


def test_a_line_separator_or_form_feed_in_a_definition_starts_no_word(runner, corpus):
    text = _import(runner, corpus, "breaks.csv")
    import kb

    base = kb.load([corpus / "out" / "dictionary.yaml"], require_motors=False)
    assert sorted(base.names) == ["BIRD", "EGG", "HEN"]
    assert "HEN" in text.split("EGG:", 1)[1].splitlines()[0]  # EGG's line names HEN


def test_a_quoted_definition_may_hold_a_line_break(runner, corpus):
    _import(runner, corpus, "quoted-newline.csv")
    import kb

    base = kb.load([corpus / "out" / "dictionary.yaml"], require_motors=False)
    assert base["EGG"].description == ("HEN",)


def test_text_outside_the_basic_plane_is_written_as_utf8_and_read_back(runner, corpus):
    text = _import(runner, corpus, "emoji.csv")
    assert "\U0001f95a" in text and "\\ud83e" not in text
    result = runner.invoke(cli, ["validate", "--no-motors", str(corpus / "out")])
    assert result.exit_code == 0, result.output


def test_a_file_name_with_a_comma_and_a_newline_stays_one_github_annotation(runner, corpus):
    bad = corpus / "a,b\n::error::x.yaml"
    bad.write_text("primitives:\n  GRASP: grasp\nwords:\n  KEEP: GRASB\n")
    result = runner.invoke(cli, ["validate", "--format", "github", str(bad)])
    annotations = [line for line in result.stdout.splitlines() if "title=E004" in line]
    assert len(annotations) == 1 and annotations[0].startswith("::error file=")
    assert (
        "file=" + str(corpus).replace(":", "%3A") + "/a%2Cb%0A%3A%3Aerror%3A%3Ax.yaml,"
        in (annotations[0])
    )


# -- checkpoints damaged or crafted ------------------------------------------------------------


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    from click.testing import CliRunner

    out = tmp_path_factory.mktemp("hostile2") / "run"
    result = CliRunner().invoke(cli, ["train", "--seeds", "2", "--out", str(out), *QUICK])
    assert result.exit_code == 0, result.output
    return out


def _reseal(d: Path) -> None:
    """Make the manifest agree with whatever was changed, as an attacker would."""
    names = sorted(p.relative_to(d).as_posix() for p in d.rglob("*") if p.name != "manifest.json")
    digests = {n: hashlib.sha256((d / n).read_bytes()).hexdigest() for n in names}
    (d / "manifest.json").write_text(json.dumps({"kind": "training run", "files": digests}))


def _manifest(files: dict[str, str]):
    def damage(d: Path) -> None:
        (d / "manifest.json").write_text(json.dumps({"kind": "training run", "files": files}))

    return damage


def _meta_edit(edit):
    def damage(d: Path) -> None:
        path = d / "seed-0.json"
        path.write_text(edit(path.read_text()))
        _reseal(d)

    return damage


def _weights_into_proc(d: Path) -> None:
    (d / "seed-0.safetensors").unlink()
    (d / "seed-0.safetensors").symlink_to("/proc/self/fd/0")


def _other_architecture(text: str) -> str:
    meta = json.loads(text)
    meta["config"]["model"] = "recurrent"
    return json.dumps(meta)


def _more_hidden_units(text: str) -> str:
    meta = json.loads(text)
    meta["config"]["hidden"] = 9
    return json.dumps(meta)


@pytest.mark.parametrize(
    ("damage", "status", "message"),
    [
        (_manifest({}), 1, "manifest.json: damaged checkpoint: it lists no seed-K.json"),
        (_manifest({"seed-0.safetensors": "0" * 64}), 1, "it lists no seed-K.json"),
        (lambda d: (d / "manifest.json").write_text("[" * 100_000), 1, "is not a manifest"),
        (lambda d: (d / "manifest.json").write_text(""), 1, "is not a manifest"),
        (_meta_edit(lambda t: '{"seed": 0, ' + t[1:]), 1, "gives the key 'seed' twice"),
        (_meta_edit(_other_architecture), 1, "its config is the 'recurrent' network's"),
        (_meta_edit(_more_hidden_units), 1, "damaged checkpoint: tensors"),
        (_weights_into_proc, 1, "seed-0.safetensors is not a regular file"),
    ],
)
def test_a_damaged_or_resealed_checkpoint_is_refused(
    runner, checkpoint, tmp_path, damage, status, message
):
    copy = tmp_path / "copy"
    shutil.copytree(checkpoint, copy, symlinks=True)
    damage(copy)
    args = ["activate", "KEEP", "--checkpoint", str(copy), "--network-seed", "0"]
    result = runner.invoke(cli, args)
    assert result.exit_code == status, result.output
    assert message in result.output and "Traceback" not in result.output


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["KEEP"], "holds 2 seeds (0-1); choose one of them"),
        (["KEEP", "--network-seed", "7"], "has no seed 7; it holds 0-1"),
    ],
)
def test_a_seed_the_checkpoint_does_not_hold_is_a_usage_error(runner, checkpoint, args, message):
    result = runner.invoke(cli, ["activate", *args, "--checkpoint", str(checkpoint)])
    assert result.exit_code == 2, result.output
    assert message in result.output


def test_a_checkpoint_names_its_lexicon_files_without_their_paths(checkpoint):
    meta = json.loads((checkpoint / "seed-0.json").read_text())
    assert meta["lexicon"]["files"] == ["stramandinoli2011.yaml"]
    assert str(Path.home()) not in (checkpoint / "seed-0.json").read_text()


def test_force_never_replaces_a_directory_with_a_foreign_manifest(runner, tmp_path):
    notes = tmp_path / "webapp"
    notes.mkdir()
    (notes / "manifest.json").write_text('{"name": "webapp", "icons": []}')
    (notes / "index.html").write_text("<html>mine</html>")
    result = runner.invoke(cli, ["train", "--out", str(notes), "--force", *QUICK])
    assert result.exit_code == 1, result.output
    assert "it is not a training run groundwork wrote" in result.output
    assert (notes / "index.html").read_text() == "<html>mine</html>"


@pytest.mark.parametrize(
    ("make", "status", "message"),
    [
        (lambda lock: lock.mkdir(), 1, "is a directory; remove it"),
        (lambda lock: os.mkfifo(lock), 1, "is not a regular file"),
        (lambda lock: lock.write_text("9" * 500), 0, "wrote 1 checkpoint"),
    ],
)
def test_a_lock_that_is_no_lock_file_is_refused_and_a_dead_ones_taken(
    runner, tmp_path, make, status, message
):
    make(tmp_path / ".run.lock")
    result = runner.invoke(cli, ["train", "--out", str(tmp_path / "run"), "--iterations", "200"])
    assert result.exit_code == status, result.output
    assert message in result.output


# -- the Python API keeps the one hierarchy ----------------------------------------------------


def test_a_config_out_of_range_is_our_config_error():
    from groundwork.errors import UsageError
    from net import TrainingConfig
    from net.errors import ConfigError

    with pytest.raises(ConfigError, match="iterations: Input should be greater than") as caught:
        TrainingConfig(iterations=-1)
    assert isinstance(caught.value, UsageError) and caught.value.exit_code == 2


def test_a_hand_the_robot_does_not_have_exits_2_as_on_the_command_line(runner):
    import kb
    from groundwork.app.robot import run_word
    from sim import RunOptions
    from sim.errors import SimError

    with pytest.raises(SimError, match="iCub has no hand 'claw'") as caught:
        run_word(kb.load(), "GRASP", RunOptions(hand="claw"))
    assert (
        caught.value.exit_code
        == 2
        == runner.invoke(cli, ["run", "GRASP", "--hand", "claw"]).exit_code
    )


# -- a newcomer's first hour -------------------------------------------------------------------


def test_every_option_help_is_in_one_style_without_internal_references():
    import importlib
    import re

    import click

    from groundwork.cli import COMMANDS

    def options(command: click.Command):
        if isinstance(command, click.Group):
            for sub in command.commands.values():
                yield from options(sub)
        yield from (p for p in command.params if isinstance(p, click.Option) and not p.hidden)

    found = []
    for name, (target, *_) in COMMANDS.items():
        module, attribute = target.split(":")
        module = module if "." in module else f"groundwork.cli.{module}"
        for option in options(getattr(importlib.import_module(module), attribute)):
            text = re.sub(r"\s*\[default: [^\]]*\]$", "", option.help or "")
            if (
                not text[:1].isupper()
                or not text.rstrip(")]").endswith(".")
                or re.search(r"issue \d|\b1 (seeds|words)\b", text)
            ):
                found.append((name, option.opts[0], text))
    assert found == []


def test_analyze_takes_figures_and_keeps_plots_as_a_hidden_alias(runner, tmp_path):
    for flag in ("--figures", "--plots"):
        out = tmp_path / flag.strip("-")
        result = runner.invoke(cli, ["analyze", flag, str(out), "-q"])
        assert result.exit_code == 0, result.output
        assert any(out.glob("*.png"))
    assert "--plots" not in runner.invoke(cli, ["analyze", "--help"]).output


def test_training_shows_progress_lines_where_a_log_is_read(runner, tmp_path):
    result = runner.invoke(cli, ["train", "--out", str(tmp_path / "run"), "--iterations", "200"])
    assert result.exit_code == 0, result.output
    assert "1 seed: started (600 iterations)" in result.stderr  # 3 levels of 200
    assert "1 seed: done in" in result.stderr


def test_the_doubling_lexicon_of_the_readme_is_shipped(runner):
    result = runner.invoke(
        cli, ["expand", "X60", "lexicon/examples/doubling.yaml", "--limit", "20"]
    )
    assert result.exit_code == 0, result.output
    assert "1,152,921,504,606,846,976 primitives in all" in result.output


def test_the_schema_kinds_in_the_docs_are_the_commands(runner):
    import re

    kinds = re.search(r"`kb schema ([a-z|]+)`", (ROOT / "docs" / "cli.md").read_text()).group(1)
    usage = runner.invoke(cli, ["schema", "--help"]).output
    assert "{" + kinds + "}" in usage


def test_activate_says_what_active_and_generated_are(runner, checkpoint):
    args = ["activate", "KEEP", "--checkpoint", str(checkpoint), "--network-seed", "0"]
    text = runner.invoke(cli, args).output
    assert "active and generated: the outputs above the threshold 0.5" in text
    data = json.loads(runner.invoke(cli, [*args, "--format", "json"]).output)
    assert data["legend"].startswith("active and generated")


# -- processes ---------------------------------------------------------------------------------


def test_a_closed_standard_input_is_a_clean_error(tmp_path):
    closed = subprocess.run(
        ["bash", "-c", f"{sys.executable} -c 'from groundwork.cli import main; main()' "
         "validate - <&-"],
        capture_output=True, text=True, timeout=60, cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )  # fmt: skip
    assert closed.returncode == 1, closed.stderr
    assert "<stdin>:1:1: E014 cannot read the file: standard input is closed" in closed.stdout
    assert "Traceback" not in closed.stderr


def _children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(child) for child in text.split()]


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(") ", 1)[1][0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux's /proc")
def test_killing_training_kills_its_workers(tmp_path):
    args = ["--seeds", "2", "--workers", "2", "--iterations", "5000000", "--record-every", "1000"]
    parent = subprocess.Popen(
        [sys.executable, "-c", "from groundwork.cli import main; main()", "train", *args, "-q"],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    try:
        deadline = time.monotonic() + 60
        while len(_children(parent.pid)) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
        workers = _children(parent.pid)
        assert len(workers) >= 2, "the workers never started"
        time.sleep(1)
        parent.send_signal(signal.SIGKILL)
        parent.wait(timeout=10)
        deadline = time.monotonic() + 15
        while any(map(_alive, workers)) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not any(map(_alive, workers)), "a worker outlived the killed training"
    finally:
        parent.kill()
        for worker in _children(parent.pid):
            os.kill(worker, signal.SIGKILL)


@pytest.mark.slow
def test_a_replication_with_a_truncated_file_is_not_kept(runner, tmp_path):
    out = tmp_path / "replication"
    args = ["replicate", "--seeds", "2", "--out", str(out), "-q"]
    assert runner.invoke(cli, args).exit_code == 0
    weights = out / "no-rehearsal" / "seed-1.safetensors"
    weights.write_bytes(weights.read_bytes()[:100])
    result = runner.invoke(cli, args)
    assert result.exit_code == 1, result.output
    assert "kept" not in result.output
    assert "seed-1.safetensors: does not match the replication's manifest" in result.output


@pytest.mark.slow
def test_the_readme_tour_runs_as_written(runner, tmp_path, monkeypatch):
    """The tour's lines on a starter lexicon, exactly as the README prints them."""
    import shlex

    monkeypatch.chdir(tmp_path)
    readme = (ROOT / "README.md").read_text()
    lines = [
        line.removeprefix("$ ").split("  #")[0]
        for line in readme.splitlines()
        if line.startswith("$ kb ") and ("my-lexicon/" in line or "runs/mine" in line)
        and not line.startswith("$ kb run")  # the robot's episode: tests/sim
        and ">" not in line  # a shell redirection
    ]  # fmt: skip
    assert any(line.startswith("kb activate") for line in lines)
    for line in lines:
        result = runner.invoke(cli, shlex.split(line)[1:])
        assert result.exit_code in (0, 1), (line, result.output)  # 1: a lint finding
        assert "Traceback" not in result.output, line
