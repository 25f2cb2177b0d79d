"""How many hostile inputs the hardening tests try, and how many end in anything but our own
clean error (the target: none); or, with ``--rev``, what each case of the second corpus does
on an older revision.

Without ``--rev``: runs tests/test_hostile.py (the corpus of tests/data/hostile/, special files,
damaged checkpoints, unwritable outputs) and tests/test_fuzz.py with ``--examples`` generated
inputs per format, and prints the count of each beside its failures.

    python benchmarks/bench_hostile.py --examples 1000

With ``--rev REV``: checks REV out in a temporary worktree, puts the second corpus
(tests/test_hostile2.py, tests/groundwork/test_run_directory.py and tests/conftest.py, as they
are at ``--tests-from``) into it, trains one small network there first (so that numba's
kernels are compiled once, not in the first case's time), and runs each case alone in a
subprocess with ``--timeout`` seconds, ``--memory`` GiB of address space and a /dev of its
own (``PRIVATE_DEV``), slow cases included. Each case is counted as a
clear error, a correct result, a traceback (an exception that is not ours escaped), a hang (the
timeout), a wrong success (the command succeeded, or the damage was done, where it should not
have) or a wrong error (our clean error, but not the status or message the case expects).

    nice -n 10 python benchmarks/bench_hostile.py --rev 15d93a4 --tests-from a68afd5
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CORPUS = ("tests/test_hostile2.py", "tests/groundwork/test_run_directory.py")
"""The second hostile corpus (issue 26), the default of ``--tests``."""

SUPPORT = ("tests/conftest.py",)
"""What the corpus's tests need beside them."""

PRIVATE_DEV = """set -e
mount -t tmpfs -o mode=755 none /dev
for node in null:3 zero:5 full:7 random:8 urandom:9; do
  mknod -m 666 "/dev/${node%:*}" c 1 "${node#*:}"
done
mkdir /dev/shm && mount -t tmpfs -o mode=1777 none /dev/shm
ln -s /proc/self/fd /dev/fd
for fd in 0:stdin 1:stdout 2:stderr; do ln -s "/proc/self/fd/${fd%:*}" "/dev/${fd#*:}"; done
exec "$@"
"""
"""Each case's own /dev (a mount namespace): old code told to write ``--out /dev/null --force``
replaced the machine's /dev/null with a regular file (as root), for every process on it."""

OUTCOMES = ("clear error", "correct result", "traceback", "hang", "wrong success", "wrong error")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=1000, help="generated inputs per format")
    parser.add_argument("--rev", help="count the second corpus's outcomes on this revision")
    parser.add_argument("--tests-from", default="HEAD", help="the corpus as at this revision")
    parser.add_argument("--tests", nargs="+", default=list(CORPUS), help="the corpus's files")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds a case may take")
    parser.add_argument("--memory", type=float, default=8.0, help="GiB of address space a case")
    parser.add_argument("-k", dest="keyword", help="only the cases pytest -k selects")
    args = parser.parse_args()
    if args.rev:
        sys.exit(corpus_outcomes(args))
    fuzz(args.examples)


SANDBOX = ("unshare", "--mount", "--propagation", "private", "sh", "-c", PRIVATE_DEV, "sh")
"""How each case is started: in a mount namespace of its own, with ``PRIVATE_DEV``."""


def corpus_outcomes(args: argparse.Namespace) -> int:
    """Print the outcome of every case of the corpus on ``args.rev``; 0 if all are as expected."""
    if subprocess.run([*SANDBOX, "true"], capture_output=True).returncode != 0:
        sys.exit(
            "bench_hostile --rev: each case needs a /dev of its own (unshare --mount, as root)"
        )
    revision = _git("rev-parse", "--short", args.rev)
    with tempfile.TemporaryDirectory(prefix="bench-hostile-") as scratch:
        tree = Path(scratch) / "tree"
        _git("worktree", "add", "--detach", str(tree), revision)
        try:
            for name in [*args.tests, *SUPPORT]:
                text = _git("show", f"{args.tests_from}:{name}", strip=False)
                (tree / name).parent.mkdir(parents=True, exist_ok=True)
                (tree / name).write_text(text, encoding="utf-8")
            shutil.copy(Path(__file__).with_name("hostile_probe.py"), Path(scratch))
            outcomes = _run_cases(tree, Path(scratch), args)
        finally:
            _git("worktree", "remove", "--force", str(tree))
    counts = collections.Counter(outcome for outcome, _ in outcomes.values())
    print(f"\n{len(outcomes)} cases of {', '.join(args.tests)} (as at {args.tests_from}) "
          f"on {revision}, {args.timeout:g} s each:")  # fmt: skip
    for outcome in OUTCOMES:
        print(f"  {outcome:<15}{counts[outcome]:>4}")
    return 0 if counts["clear error"] + counts["correct result"] == len(outcomes) else 1


def _run_cases(
    tree: Path, probe_dir: Path, args: argparse.Namespace
) -> dict[str, tuple[str, float]]:
    env = {**os.environ, "PYTHONPATH": f"{tree}{os.pathsep}{probe_dir}"}
    env.pop("PYTEST_ADDOPTS", None)
    pytest = [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-p", "hostile_probe",
              "-m", "slow or not slow", "-q", "--no-header", "-o", "addopts="]  # fmt: skip
    select = ["-k", args.keyword] if args.keyword else []
    listed = subprocess.run(
        [*pytest, "--collect-only", *select, *args.tests], cwd=tree,
        env={**env, "HOSTILE_PROBE": os.devnull}, capture_output=True, text=True,
    ).stdout  # fmt: skip
    cases = [line for line in listed.splitlines() if "::" in line]
    warm = [sys.executable, "-c", "from groundwork.cli import main; main()", "train",
            "--iterations", "200", "--out", str(probe_dir / "warm"), "-q"]  # fmt: skip
    subprocess.run(warm, cwd=tree, env=env, capture_output=True, timeout=900)  # numba's cache
    outcomes: dict[str, tuple[str, float]] = {}
    for case in cases:
        log = probe_dir / "probe.jsonl"
        log.unlink(missing_ok=True)
        started = time.monotonic()
        case_shown = case  # and the exception's name when one escaped the test
        try:
            done = subprocess.run(
                [*SANDBOX, *pytest, "-x", case], cwd=tree, env={**env, "HOSTILE_PROBE": str(log)},
                capture_output=True, timeout=args.timeout, preexec_fn=_limits(args.memory),
                start_new_session=True,
            )  # fmt: skip
            lines = log.read_text().splitlines() if log.exists() else []
            if not lines and done.returncode in (4, 5):  # pytest's usage error, no tests ran
                raise SystemExit(f"bench_hostile: pytest could not select {case}")
            probe = json.loads(lines[-1]) if lines else {}
            outcome = _classify(probe) if probe else "traceback"
            if outcome == "traceback" and probe.get("error"):
                case_shown = f"{case}  ({probe['error']})"
        except subprocess.TimeoutExpired:
            outcome = "hang"
        seconds = time.monotonic() - started
        outcomes[case] = (outcome, seconds)
        print(f"{outcome:<15}{seconds:6.1f} s  {case_shown}", flush=True)
    return outcomes


def _limits(gib: float) -> Callable[[], None]:
    def apply() -> None:
        limit = int(gib * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    return apply


def _classify(case: dict) -> str:
    """One of ``OUTCOMES`` for a case's probe line (``hostile_probe.py``)."""
    calls = case["calls"]
    last_failed = bool(calls) and calls[-1]["exit"] != 0
    if case["outcome"] == "passed":
        return "clear error" if case["expects_error"] or last_failed else "correct result"
    if any(call["traceback"] for call in calls) or not (case["assertion"] or case["ours"]):
        return "traceback"
    if case["ours"] or last_failed:
        return "wrong error"
    return "wrong success"


def _git(*args: str, strip: bool = True) -> str:
    done = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True)
    return done.stdout.strip() if strip else done.stdout


def fuzz(examples: int) -> None:
    """The first corpus and the fuzzers: how many inputs, how many tests fail."""
    env = {**os.environ, "GROUNDWORK_FUZZ_EXAMPLES": str(examples)}
    command = [
        sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
        "--hypothesis-show-statistics", "-rN",
        "tests/test_hostile.py", "tests/test_fuzz.py",
    ]  # fmt: skip
    result = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True)
    output = result.stdout + result.stderr
    generated = {
        name: int(count)
        for name, count in re.findall(
            r"tests/test_fuzz.py::(\w+):\n\n  - during generate phase .*?\n    - (\d+) passing",
            output,
            flags=re.S,
        )
    }
    failed = re.search(r"(\d+) failed", output)
    collected = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "--collect-only", "tests/test_hostile.py"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    ).stdout
    fixed = sum("[" in line for line in collected.splitlines())  # one parametrised case each
    print(f"fixed hostile cases (corpus, special files, checkpoints, outputs): {fixed}")
    for name, count in generated.items():
        kind = name.removeprefix("test_").removesuffix("_raise_only_our_errors")
        print(f"generated {kind}: {count}")
    total = fixed + sum(generated.values())
    failures = int(failed.group(1)) if failed else 0
    print(f"hostile inputs tried: {total}; tests failing: {failures} (target: 0)")
    sys.exit(0 if failures == 0 and result.returncode == 0 else 1)


if __name__ == "__main__":
    main()
