"""Benchmark of the knowledge base on generated lexicons of 10k to 100k words.

    python benchmarks/bench_kb.py                    # 10k, 30k, 100k words
    python benchmarks/bench_kb.py --sizes 100000 --errors 1000

Each lexicon has a tenth of its words as primitives and the rest spread over ``--depth``
levels; a word at level k names one word of level k - 1 and 1-4 more, mostly primitives
(descriptions of 2-5 words). Reported per size: the time of each phase of ``kb validate``
(read, parse, models, graph, checks), of loading, of computing the levels and of expanding
every word; then the same lexicon with ``--errors`` mistakes sprinkled in, all of which must be
reported. Targets (issue 2): at 100k words validate < 3 s, levels + expand all < 5 s, 1,000
errors reported < 10 s.
"""

from __future__ import annotations

import argparse
import random
import tempfile
import time
from collections import Counter
from pathlib import Path

import kb
from sim.names import MOTOR_PROGRAM_NAMES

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


def measure(path: Path) -> dict[str, float]:
    start = time.perf_counter()
    reading = kb.read([path], motors=MOTOR_PROGRAM_NAMES)
    figures = {f"validate.{phase}": s for phase, s in reading.seconds.items()}
    figures["validate"] = time.perf_counter() - start
    assert reading.report.ok, reading.report.summary()

    start = time.perf_counter()
    base = kb.load([path], motors=MOTOR_PROGRAM_NAMES)
    figures["load"] = time.perf_counter() - start
    start = time.perf_counter()
    levels = base.levels
    figures["levels"] = time.perf_counter() - start
    start = time.perf_counter()
    expanded = sum(len(expansion.sequence) for expansion in base.expansions().values())
    figures["expand_all"] = time.perf_counter() - start
    figures["load+levels+expand"] = figures["load"] + figures["levels"] + figures["expand_all"]
    figures["n_levels"] = len(levels)
    figures["primitives_expanded"] = expanded
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--sizes", type=int, nargs="+", default=[10_000, 30_000, 100_000])
    parser.add_argument("--depth", type=int, default=12)
    parser.add_argument("--errors", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for size in args.sizes:
            primitives, descriptions = generate(size, args.depth, args.seed)
            clean = Path(tmp) / f"clean-{size}.yaml"
            clean.write_text(render(primitives, descriptions, args.seed), encoding="utf-8")
            figures = measure(clean)
            print(
                f"\n{size:,} words ({len(primitives):,} primitives, {figures['n_levels']} levels, "
                f"{figures['primitives_expanded']:,} primitives in all expansions)"
            )
            for key in (
                "validate",
                *(k for k in figures if k.startswith("validate.")),
                "load",
                "levels",
                "expand_all",
                "load+levels+expand",
            ):
                print(f"  {key:<20} {figures[key]:7.3f} s")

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


if __name__ == "__main__":
    main()
