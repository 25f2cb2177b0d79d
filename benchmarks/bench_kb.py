"""Benchmark of the knowledge base on generated lexicons of 10k to 100k words.

    python benchmarks/bench_kb.py                    # 10k, 30k, 100k words
    python benchmarks/bench_kb.py --sizes 100000 --errors 1000
    python benchmarks/bench_kb.py --huge 60         # kb validate on 60 MB lexicons (issue 26)

Each lexicon has a tenth of its words as primitives and the rest spread over ``--depth``
levels; a word at level k names one word of level k - 1 and 1-4 more, mostly primitives
(descriptions of 2-5 words). Reported per size: the time of each phase of ``kb validate``
(read, parse, models, graph, checks) beside the floor measured in the same minutes, the bare
libyaml compose of the same file (``yaml.compose`` with ``CSafeLoader``, the text read first,
the cyclic collector paused as ``kb`` pauses it). Each is timed as a user meets it, in a fresh
process that reads the file once (``kb validate`` is one read a process; reads repeated in one
process run slower, on a heap the ones before left fragmented), the two in turn, the best
of ``--repeat`` runs of each; loading, the levels, and every word's expansion size and primitive
set (bottom-up from the DAG); the peak memory of ``kb validate`` in a fresh process beside the
file's size; then the same lexicon with ``--errors`` mistakes sprinkled in, all of which must be
reported. Last, the doubling lexicon (X1: X0 and X0, ..., X60: X59 and X59): the peak memory
of ``kb validate`` and ``kb expand X60`` on it.

Targets: at 100k words validate <= 3x the compose floor (issue 14) and peak memory <= 30x the
file (issue 9); levels + expansions < 5 s, 1,000 errors reported < 10 s (issue 2).

``--huge MB`` instead writes lexicons of about MB megabytes in the shapes a hostile or careless
user makes (``HUGE_SHAPES``: millions of short words, the same on one line, one description of
millions of words, 200,000 undefined words, a cycle through every word, and the most short
words kb reads, ``kb.source.MAX_WORDS``, at any size) and runs the whole ``kb validate``
process on each under ``/usr/bin/time -v``: its wall and CPU time, its peak memory beside the
file's size, its exit code and its summary line. Target (issue 26): each done in <= 60 s with
memory a small multiple of the file.
"""

from __future__ import annotations

import argparse
import json
import random
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import kb
from kb.source import MAX_WORDS
from sim.names import MOTOR_PROGRAM_NAMES

_PEAK = """
import sys
from groundwork.cli import cli
try:
    cli.main(sys.argv[1:], prog_name="kb", standalone_mode=False)
except SystemExit:
    pass
# VmHWM is this process's own peak (ru_maxrss would count the parent's size before exec)
peak = next(line for line in open("/proc/self/status") if line.startswith("VmHWM"))
print(int(peak.split()[1]), file=sys.stderr)
"""

ERROR_KINDS = ("undefined", "duplicate", "bad_name", "motor", "self_cycle", "empty", "syntax")
EXPECTED_CODE = {
    "undefined": "E004",
    "duplicate": "E005",
    "bad_name": "E011",
    "motor": "E009",
    "self_cycle": "E008",
    "empty": "E010",
    "syntax": "E013",
}


def generate(size: int, depth: int, seed: int) -> tuple[list[str], dict[str, list[str]]]:
    """Primitive names and the descriptions of the defined words, level by level."""
    rng = random.Random(seed)
    primitives = [f"PRIM_{i:06d}" for i in range(size // 10)]
    n_defined = size - len(primitives)
    levels: list[list[str]] = [primitives]
    below: list[str] = []
    descriptions: dict[str, list[str]] = {}
    for level in range(1, depth + 1):
        below.extend(levels[-1])
        count = n_defined // depth + (1 if level <= n_defined % depth else 0)
        names = [f"WORD_{len(descriptions) + i:06d}" for i in range(count)]
        for name in names:
            others = [
                rng.choice(primitives) if rng.random() < 0.75 else rng.choice(below)
                for _ in range(rng.randint(1, 4))
            ]
            words = [rng.choice(levels[-1]), *others]
            rng.shuffle(words)
            descriptions[name] = words
        levels.append(names)
    return primitives, descriptions


def render(primitives: list[str], descriptions: dict[str, list[str]], seed: int) -> str:
    """The lexicon as YAML, a tenth of the words in the long form."""
    rng = random.Random(seed)
    motors = MOTOR_PROGRAM_NAMES
    lines = ["name: generated", "primitives:"]
    for i, name in enumerate(primitives):
        motor = motors[i % len(motors)]
        lines.append(
            f"  {name}: {{motor: {motor}, gloss: p}}"
            if rng.random() < 0.1
            else f"  {name}: {motor}"
        )
    lines.append("words:")
    for name, words in descriptions.items():
        if rng.random() < 0.1:
            lines.append(f"  {name}: {{is: [{', '.join(words)}], gloss: a generated word}}")
        else:
            lines.append(f"  {name}: {' and '.join(words)}")
    return "\n".join(lines) + "\n"


def sprinkle(
    primitives: list[str], descriptions: dict[str, list[str]], errors: int, seed: int
) -> tuple[str, Counter[str]]:
    """The lexicon with ``errors`` mistakes, each of which gives exactly one diagnostic."""
    rng = random.Random(seed)
    kinds = [ERROR_KINDS[i % len(ERROR_KINDS)] for i in range(errors)]
    n_motor = kinds.count("motor")
    motor_victims = set(rng.sample(primitives, n_motor))
    word_victims = iter(rng.sample(list(descriptions), errors - n_motor))
    lines_for = {name: f"  {name}: {' and '.join(words)}" for name, words in descriptions.items()}
    duplicates = []
    for kind in kinds:
        if kind == "motor":
            continue
        name = next(word_victims)
        words = list(descriptions[name])
        if kind == "undefined":
            words[0] = words[0][:-1] + "X" + words[0][-1]
        elif kind == "duplicate":
            duplicates.append(lines_for[name])
        elif kind == "bad_name":
            words[-1] = words[-1].lower()
        elif kind == "self_cycle":
            words.append(name)
        if kind == "empty":
            lines_for[name] = f"  {name}: []"
        elif kind == "syntax":
            lines_for[name] = f"  {name}: {', '.join(words)}"
        else:
            lines_for[name] = f"  {name}: {' and '.join(words)}"
    lines = ["name: generated with errors", "primitives:"]
    lines += [
        f"  {name}: {'levitate' if name in motor_victims else MOTOR_PROGRAM_NAMES[i % 12]}"
        for i, name in enumerate(primitives)
    ]
    lines += ["words:", *lines_for.values(), *duplicates]
    return "\n".join(lines) + "\n", Counter(EXPECTED_CODE[kind] for kind in kinds)


_FLOOR = """
import gc, json, sys, time
import yaml
text = open(sys.argv[1], encoding="utf-8").read()
gc.disable()
start = time.perf_counter()
root = yaml.compose(text, Loader=yaml.CSafeLoader)
print(json.dumps({"seconds": time.perf_counter() - start}))
"""
"""The floor: the bare libyaml compose of the file, its text read first, the collector paused."""

_VALIDATE = """
import json, sys, time
import kb
from sim.names import MOTOR_PROGRAM_NAMES
start = time.perf_counter()
reading = kb.read([sys.argv[1]], motors=MOTOR_PROGRAM_NAMES)
elapsed = time.perf_counter() - start
assert reading.report.ok, reading.report.summary()
print(json.dumps({"seconds": elapsed, "phases": reading.seconds}))
"""
"""What ``kb validate`` does with the file, reading it included, the imports left out."""


def fresh(program: str, path: Path) -> dict:
    """What ``program`` prints (JSON) run on ``path`` in a fresh process."""
    run = subprocess.run(
        [sys.executable, "-c", program, str(path)], capture_output=True, text=True, check=True
    )
    return json.loads(run.stdout)


def peak_memory(*arguments: str) -> int:
    """Peak resident memory (bytes) of a fresh process running ``kb ARGUMENTS``."""
    run = subprocess.run(
        [sys.executable, "-c", _PEAK, *arguments], capture_output=True, text=True, check=False
    )
    return int(run.stderr.strip().splitlines()[-1]) * 1024


def measure(path: Path, repeat: int) -> dict[str, float]:
    """The figures of one lexicon; the floor and validate are the best of ``repeat`` fresh
    processes each, taken in turn (on a loaded machine the best run is the one least
    disturbed)."""
    figures: dict[str, float] = {"compose floor": float("inf"), "validate": float("inf")}
    for _ in range(repeat):
        figures["compose floor"] = min(figures["compose floor"], fresh(_FLOOR, path)["seconds"])
        run = fresh(_VALIDATE, path)
        if run["seconds"] < figures["validate"]:
            figures["validate"] = run["seconds"]
            figures.update({f"validate.{phase}": s for phase, s in run["phases"].items()})

    start = time.perf_counter()
    base = kb.load([path], motors=MOTOR_PROGRAM_NAMES)
    figures["load"] = time.perf_counter() - start
    start = time.perf_counter()
    levels = base.levels
    figures["levels"] = time.perf_counter() - start
    start = time.perf_counter()
    expanded = 0
    for level in levels:
        for name in level.words:
            expanded += base.expansion_size(name)
            base.primitive_set(name)
    figures["expansions"] = time.perf_counter() - start
    figures["load+levels+expansions"] = figures["load"] + figures["levels"] + figures["expansions"]
    figures["n_levels"] = len(levels)
    figures["primitives_expanded"] = expanded
    return figures


def doubling(path: Path, levels: int = 60) -> None:
    lines = ["primitives:", "  X0: grasp", "words:"]
    lines += [f"  X{i}: X{i - 1} and X{i - 1}" for i in range(1, levels + 1)]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _short_name(index: int) -> str:
    """A distinct short word name for each index (A, B, ..., Z, AA, BA, ...): no '_' in it."""
    letters = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
    digits = letters + "0123456789"
    name = letters[index % 26]
    index //= 26
    while index:
        name += digits[index % 36]
        index //= 36
    return name


HUGE_SHAPES = (
    "short words",
    "one line",
    "one long description",
    "200k undefined",
    "one cycle",
    "as many short words as kb reads",
)


def huge(shape: str, megabytes: float) -> str:
    """A lexicon of about ``megabytes`` MB in one of ``HUGE_SHAPES``."""
    size = int(megabytes * 2**20)
    head = "primitives:\n  P_: grasp\nwords:\n"
    if shape == "short words":  # ~12 bytes a word: 5.2 million in 60 MB
        return head + "".join(f"  {_short_name(i)}: P_\n" for i in range(size // 12))
    if shape == "one long description":
        return head + "  W_: P_" + " and P_" * ((size - 20) // 7) + "\n"
    # the next two: as many words as kb reads (MAX_WORDS), descriptions as long as fills the size
    count = min(MAX_WORDS, size // 20)
    padding = "".join(f" and P{i}_" for i in range(max((size // count - 20) // 8, 0)))
    head = head.replace(
        "  P_: grasp\n", "  P_: grasp\n" + "".join(f"  P{i}_: grasp\n" for i in range(9))
    )
    if shape == "200k undefined":  # one word in five names a word no one defines
        return head + "".join(
            f"  {_short_name(i)}: {'U' if i % 5 == 0 else 'P'}_{padding}\n" for i in range(count)
        )
    if shape == "one cycle":  # every word described by the next, the last by the first
        return head + "".join(
            f"  {_short_name(i)}: {_short_name((i + 1) % count)}{padding}\n" for i in range(count)
        )
    if shape == "as many short words as kb reads":  # MAX_WORDS of them, whatever the size
        return head + "".join(f"  {_short_name(i)}: P_\n" for i in range(MAX_WORDS))
    if shape == "one line":  # the short words in one flow mapping on one line
        entries = ", ".join(f"{_short_name(i)}: P_" for i in range(size // 11))
        return f"primitives: {{P_: grasp}}\nwords: {{{entries}}}\n"
    raise ValueError(shape)


def huge_run(path: Path) -> tuple[float, float, int, int, str]:
    """Wall and CPU seconds, peak memory (bytes), exit code and last line of
    ``kb validate PATH`` run in a fresh process under ``/usr/bin/time -v``."""
    command = [sys.executable, "-c", "from groundwork.cli import main; main()", "validate"]
    run = subprocess.run(
        ["/usr/bin/time", "-v", *command, str(path)], capture_output=True, text=True, check=False
    )
    timed = dict(line.strip().rsplit(": ", 1) for line in run.stderr.splitlines() if ": " in line)
    minutes, seconds = timed["Elapsed (wall clock) time (h:mm:ss or m:ss)"].rsplit(":", 1)
    wall = float(seconds) + 60 * float(minutes.split(":")[-1])
    peak = int(timed["Maximum resident set size (kbytes)"]) * 1024
    lines = [line for line in (run.stdout + run.stderr).splitlines() if line[:1] not in "\t "]
    said = next((line for line in reversed(lines) if "word" in line), "")
    cpu = float(timed["User time (seconds)"]) + float(timed["System time (seconds)"])
    return wall, cpu, peak, int(timed["Exit status"]), said


def huge_lexicons(megabytes: float, directory: Path) -> None:
    print(f"kb validate on lexicons of about {megabytes:g} MB (whole process, /usr/bin/time -v)")
    for shape in HUGE_SHAPES:
        path = directory / f"{shape.replace(' ', '-')}.yaml"
        path.write_text(huge(shape, megabytes), encoding="utf-8")
        size = path.stat().st_size
        wall, cpu, peak, code, said = huge_run(path)
        verdict = "ok" if wall <= 60 else "OVER"
        print(
            f"  {shape:<32} {_mb(size)}  {wall:6.1f} s (CPU {cpu:5.1f} s)  peak {_mb(peak)} "
            f"({peak / size:5.1f}x the file)  exit {code}  {verdict}\n    {said[:150]}"
        )
        path.unlink()


def _mb(size: float) -> str:
    return f"{size / 2**20:7.1f} MB"


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--sizes", type=int, nargs="+", default=[10_000, 30_000, 100_000])
    parser.add_argument("--depth", type=int, default=12)
    parser.add_argument("--errors", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--repeat", type=int, default=3, help="Runs of the floor and of validate (best taken)."
    )
    parser.add_argument(
        "--huge", type=float, metavar="MB", help="Only the hostile lexicons of about MB MB."
    )
    args = parser.parse_args()
    if args.huge:
        with tempfile.TemporaryDirectory() as tmp:
            huge_lexicons(args.huge, Path(tmp))
        return
    with tempfile.TemporaryDirectory() as tmp:
        for size in args.sizes:
            primitives, descriptions = generate(size, args.depth, args.seed)
            clean = Path(tmp) / f"clean-{size}.yaml"
            clean.write_text(render(primitives, descriptions, args.seed), encoding="utf-8")
            figures = measure(clean, args.repeat)
            print(
                f"\n{size:,} words ({len(primitives):,} primitives, {figures['n_levels']} levels, "
                f"{figures['primitives_expanded']:,} primitives in all expansions)"
            )
            ratio = figures["validate"] / figures["compose floor"]
            print(
                f"  {'validate':<24} {figures['validate']:7.3f} s   floor (bare compose) "
                f"{figures['compose floor']:.3f} s: {ratio:.2f}x (target <= 3x)"
            )
            for key in (
                *(k for k in figures if k.startswith("validate.")),
                "load",
                "levels",
                "expansions",
                "load+levels+expansions",
            ):
                print(f"  {key:<24} {figures[key]:7.3f} s")
            size_on_disk = clean.stat().st_size
            peak = peak_memory("validate", str(clean))
            baseline = peak_memory("validate", "--codes")
            print(
                f"  {'validate peak memory':<24} {_mb(peak)}   file {_mb(size_on_disk)}: "
                f"{peak / size_on_disk:.1f}x (target <= 30x); "
                f"{(peak - baseline) / size_on_disk:.1f}x above the {_mb(baseline).strip()} "
                "of starting kb"
            )

            text, expected = sprinkle(
                primitives, descriptions, min(args.errors, len(descriptions)), args.seed
            )
            broken = Path(tmp) / f"broken-{size}.yaml"
            broken.write_text(text, encoding="utf-8")
            start = time.perf_counter()
            report = kb.validate([broken], motors=MOTOR_PROGRAM_NAMES)
            elapsed = time.perf_counter() - start
            found = Counter(d.code for d in report.errors)
            assert found == expected, (found, expected)
            print(
                f"  with {sum(expected.values()):,} errors: all {len(report.errors):,} reported "
                f"in {elapsed:.3f} s ({', '.join(f'{c} x{n}' for c, n in sorted(found.items()))})"
            )

        path = Path(tmp) / "doubling.yaml"
        doubling(path)
        print(f"\ndoubling lexicon ({path.stat().st_size:,} bytes, X60 = 2**60 primitives)")
        for arguments in (("validate",), ("expand", "X60", "--limit", "1000")):
            start = time.perf_counter()
            peak = peak_memory(*arguments, str(path))
            print(
                f"  kb {' '.join(arguments):<24} peak {_mb(peak)}, "
                f"{time.perf_counter() - start:.2f} s (process included)"
            )


if __name__ == "__main__":
    main()
