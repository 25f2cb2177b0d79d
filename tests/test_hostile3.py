"""The third hostile corpus (issue 26): one command line, and more of what a careless or
hostile user types: counts in other scripts' digits, searches without end, an empty word list.

Every case ends in our own clear error with the status docs/cli.md gives, quickly (the bounds
are checked before any work), or in a correct result.
"""

import importlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import click
import pytest

from groundwork.cli import COMMANDS, cli

ROOT = Path(__file__).parents[1]
HUGE = "99999999999999999999999"
DICTIONARY = "words:\n  EGG: [HEN]\n  HEN: [EGG, BIRD]\n  BIRD: [HEN]\n"


def _kernel(n: int = 40) -> str:
    """A dictionary no reduction rule solves: each word defined by four others (seeded)."""
    import random

    words = [f"W{i}" for i in range(n)]
    rng = random.Random(1)
    lines = [f"  {w}: [{', '.join(rng.sample([x for x in words if x != w], 4))}]" for w in words]
    return "\n".join(["words:", *lines]) + "\n"


def _parameters():
    """Every option and argument of every command, hidden ones too."""

    def walk(command: click.Command):
        if isinstance(command, click.Group):
            for name in command.list_commands(click.Context(command)):
                yield from walk(command.get_command(click.Context(command), name))
        yield from ((command.name, p) for p in command.params)

    for target, *_ in COMMANDS.values():
        module, attribute = target.split(":")
        yield from walk(getattr(importlib.import_module(f"groundwork.cli.{module}"), attribute))


def _options():
    """Every option of every command, hidden ones too."""
    return [(c, p) for c, p in _parameters() if isinstance(p, click.Option)]


@pytest.fixture
def files(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "dictionary.yaml").write_text(DICTIONARY)
    (tmp_path / "kernel.yaml").write_text(_kernel())
    (tmp_path / "record-every-huge.yaml").write_text(f"record_every: {HUGE}\n")
    return tmp_path


CASES = [
    # one count type: bounded before the work, in the digits 0-9, one message
    (["evaluate", "--seeds", "0"], "'--seeds': 0 is not in the range 1<=x<=100000."),
    (["evaluate", "--seeds", HUGE], f"'--seeds': {HUGE} is not in the range 1<=x<=100000."),
    (["evaluate", "--workers", "1025"], "'--workers': 1025 is not in the range 1<=x<=1024."),
    (["train", "--record-every", HUGE, "-q"], "is not in the range 1<=x<=10000000."),  # numba
    (["train", "--hidden", "0", "-q"], "'--hidden': 0 is not in the range 1<=x<=10000."),
    (["train", "--momentum", "1", "-q"], "'--momentum': 1.0 is not in the range 0<=x<1."),
    (["train", "--learning-rate", "nan", "-q"], "'nan' is not a finite number."),
    (["replicate", "--restart-stuck", "101", "-q"], "101 is not in the range 0<=x<=100."),
    (["analyze", "--dictionary", "kernel.yaml", "--swap-rounds", HUGE], "0<=x<=10000."),  # hung
    (["analyze", "--dictionary", "kernel.yaml", "--moves", HUGE], "0<=x<=1000000000."),
    (["analyze", "--dictionary", "kernel.yaml", "--nodes", "0"], "1<=x<=100000000."),
    (["ground", "--dictionary", "kernel.yaml", "--lexicon", "g.yaml", "--rounds", HUGE], "10000"),
    (["train", "--seeds", "\u0663", "-q"], "'\u0663' is not a whole number in the digits 0-9."),
    (["expand", "GRASP", "--limit", "\uff12"], "is not a whole number in the digits 0-9."),
    (["train", "--first-seed", "1_0", "-q"], "'1_0' is not a whole number in the digits 0-9."),
    (["train", "--iterations", "1e3", "-q"], "'1e3' is not a whole number in the digits 0-9."),
    # words and files
    (["evaluate", "--words", ",,,"], "'--words': ',,,' names no word"),
    (["evaluate", "--words", ""], "'--words': '' names no word"),
    (["ground", "--dictionary", "dictionary.yaml"], "Missing option '--lexicon'."),
    (["ground", "--dictionary", "dictionary.yaml", "--lexicon", "."], "is a directory"),
    (["ground", "--dictionary", "dictionary.yaml", "--out", "a", "--lexicon", "b"], "alone"),
    (["import", "table", "--file", "dictionary.yaml", "--out", "dictionary.yaml"], "is a file"),
    (["train", "--config", ".", "-q"], "'--config': File '.' is a directory."),
    (["validate", "a/" * 3000], "file name too long"),  # was OSError from pathlib
    (["expand", "GRASP", "b" * 5000], "file name too long"),
]


@pytest.mark.parametrize(("args", "message"), CASES, ids=lambda v: str(v)[:60])
def test_a_hostile_count_or_name_is_refused_before_any_work(runner, files, args, message):
    started = time.perf_counter()
    result = runner.invoke(cli, args)
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert time.perf_counter() - started < 30  # nothing was trained, searched or run
    assert sorted(p.name for p in files.iterdir()) == [
        "dictionary.yaml",
        "kernel.yaml",
        "record-every-huge.yaml",
    ]


def test_a_config_files_huge_record_every_is_refused_where_it_is_written(runner, files):
    result = runner.invoke(cli, ["train", "--config", "record-every-huge.yaml", "-q"])
    assert result.exit_code == 1, result.output
    assert "record-every-huge.yaml:1:15: record_every: Input should be less than or equal" in (
        result.output
    )


# -- one command line --------------------------------------------------------------------------

SHOWN_ONLY = {
    "--depth", "--primitives-limit", "--levels", "--max-length", "--forgetting-every",
}
"""Whole-number options that only cap what is shown or kept, or how seldom something is
measured: any size costs no work."""


def test_every_count_option_is_one_bounded_type():
    from groundwork.cli.options import Count

    found = []
    for command, option in _options():
        if option.is_flag or not isinstance(option.type, click.types.IntParamType):
            continue
        bounded = isinstance(option.type, Count) and (
            option.type.max is not None or option.opts[0] in SHOWN_ONLY
        )
        if not bounded:
            found.append((command, option.opts[0]))
    assert found == []


def test_every_out_option_is_a_directory():
    outs = [(c, o) for c, o in _options() if "--out" in o.opts and not o.hidden]
    assert len(outs) >= 5  # train, replicate, evaluate, import wordnet, import table
    for command, option in outs:
        assert isinstance(option.type, click.Path), command
        assert not option.type.file_okay and option.type.dir_okay, command


def test_every_path_refuses_an_empty_value(runner):
    """'' would be the current directory: read as a lexicon, written into, or replaced."""
    from groundwork.cli.options import NonEmptyPath

    paths = [(c, p) for c, p in _parameters() if isinstance(p.type, click.Path)]
    assert len(paths) >= 20
    assert [(c, p.name) for c, p in paths if not isinstance(p.type, NonEmptyPath)] == []
    for args in (["validate", ""], ["evaluate", "--out", ""], ["train", "--config", ""]):
        result = runner.invoke(cli, args)
        assert result.exit_code == 2, (args, result.output)
        assert "an empty path names no file or directory: give one." in result.output


def test_ground_writes_its_lexicon_and_reads_out_as_its_former_name(runner, files):
    new = runner.invoke(cli, ["ground", "--dictionary", "dictionary.yaml", "--lexicon", "a.yaml"])
    assert new.exit_code == 0, new.output
    assert "wrote a.yaml: 1 primitive (the grounding set, minimum) and 2 words in 1 level" in (
        new.stdout
    )
    assert "warning" not in new.stderr
    old = runner.invoke(cli, ["ground", "--out", "b.yaml", "--dictionary", "dictionary.yaml"])
    assert old.exit_code == 0, old.output
    assert (files / "b.yaml").read_text() == (files / "a.yaml").read_text()
    assert "warning: --out is the former name of --lexicon; use --lexicon" in old.stderr
    shown = runner.invoke(cli, ["ground", "--help"]).output
    assert "--lexicon FILE" in shown and "--out" not in shown


def test_a_former_figure_option_says_its_new_name(runner, tmp_path):
    result = runner.invoke(cli, ["analyze", "--plots", str(tmp_path / "p"), "-q"])
    assert result.exit_code == 0, result.output
    assert "warning: --plots is the former name of --figures; use --figures" in result.stderr
    assert any((tmp_path / "p").glob("*.png"))


# -- processes: the streams and signals a shell gives ------------------------------------------


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_a_full_disk_under_standard_output_is_a_clean_error():
    with open("/dev/full", "w") as full:
        done = subprocess.run(
            [sys.executable, "-c", "from groundwork.cli import main; main()", "levels"],
            stdout=full, stderr=subprocess.PIPE, text=True, timeout=60,
            env={**os.environ, "PYTHONPATH": str(ROOT)},
        )  # fmt: skip
    assert done.returncode == 1
    assert done.stderr == "kb: error: cannot write standard output: no space left on device\n"


def test_a_closed_standard_output_is_an_error_not_a_silent_success():
    command = f"{sys.executable} -c 'from groundwork.cli import main; main()' levels >&-"
    done = subprocess.run(
        ["bash", "-c", command], capture_output=True, text=True, timeout=60,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )  # fmt: skip
    assert done.returncode == 1, done.stderr
    assert "kb: error: standard output is closed; give it a file (> FILE)" in done.stderr


def test_an_interrupted_training_stops_at_once_and_leaves_nothing(tmp_path):
    args = ["train", "--out", "run", "--iterations", "5000000", "--record-every", "1000"]
    training = subprocess.Popen(
        [sys.executable, "-c", "from groundwork.cli import main; main()", *args],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # as a terminal's
    )  # fmt: skip
    try:
        assert "started" in training.stderr.readline()  # the training is under way
        time.sleep(0.5)
        training.send_signal(signal.SIGINT)
        stopped = time.monotonic()
        _, stderr = training.communicate(timeout=30)
    finally:
        training.kill()
    assert time.monotonic() - stopped < 10
    assert training.returncode == 130
    assert stderr.strip().endswith("kb: interrupted") and "Traceback" not in stderr
    assert os.listdir(tmp_path) == []  # no run, no staging directory, no lock


def test_force_into_a_users_directory_says_why_it_is_not_a_run(runner, tmp_path):
    mine = tmp_path / "notes"
    mine.mkdir()
    (mine / "todo.txt").write_text("mine")
    result = runner.invoke(cli, ["train", "--out", str(mine), "--force", "--iterations", "200"])
    assert result.exit_code == 1, result.output
    assert "it is not a training run groundwork wrote (it has no manifest.json)" in result.output
    assert "write it again" not in result.output  # the advice for a checkpoint cut short
    assert (mine / "todo.txt").read_text() == "mine"
