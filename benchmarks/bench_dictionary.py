"""Grounding transfer at the scale of a dictionary: ``kb train --model dictionary`` for each
reading of a grid, with the time, the memory and the figures of each.

    python benchmarks/bench_dictionary.py first-grounded.yaml            # the readings grid
    python benchmarks/bench_dictionary.py first-grounded.yaml --grid benchmarks/grids/x.yaml
    python benchmarks/bench_dictionary.py first-grounded.yaml --levels 40  # its first 40 levels
    python benchmarks/bench_dictionary.py --csv my-dictionary.csv        # import, ground, train
    python benchmarks/bench_dictionary.py first-grounded.yaml --progress runs/.wn.progress

Each reading is one ``kb train LEXICON --model dictionary --config FILE --format json`` in a
process of its own, so that its time and memory are its own: wall clock, CPU seconds of the
process (on a loaded machine the CPU time is what a quiet core would take) and its peak
resident memory (``getrusage``'s ``ru_maxrss`` of the child). ``--csv`` first makes the lexicon
the way a user would: ``kb import table`` and ``kb ground``. Targets (issue 25): the
first-senses WordNet (143,684 words) in at most 30 minutes and 8 GB.

Printed: a table of every reading (time, memory, and over every word of the lexicon the F1,
exact, discriminability and F1 at the end of grounding transfer and of its control trained on
the symbolic sets), then each reading's report by depth; ``--json`` writes them all.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from groundwork.files import slug, write_json
from net.readings import load_grid

KB = [sys.executable, "-c", "from groundwork.cli import main; main()"]
"""The ``kb`` command of this checkout."""
GRID = Path(__file__).parent / "grids" / "dictionary.yaml"
TARGET_SECONDS = 30 * 60
TARGET_BYTES = 8 * 2**30


def kb(*args: str) -> subprocess.CompletedProcess[str]:
    """Run ``kb`` as a user would (this checkout's), failing loudly."""
    command = [*KB, *args]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode:
        sys.exit(f"kb {' '.join(args)} failed:\n{done.stderr}")
    return done


def measured(*args: str) -> tuple[dict, dict[str, float]]:
    """``kb ARGS --format json`` in a child process: its JSON, and its wall clock, CPU seconds
    and peak memory."""
    started = time.perf_counter()
    pid = os.fork()
    if pid == 0:  # the child: only kb, so that its rusage is the command's own
        out = os.open(args[-1], os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(out, 1)
        os.execv(sys.executable, [*KB, *args[:-1]])
    _, status, usage = os.wait4(pid, 0)
    wall = time.perf_counter() - started
    if os.waitstatus_to_exitcode(status):
        sys.exit(f"kb {' '.join(args[:-1])} failed")
    data = json.loads(Path(args[-1]).read_text(encoding="utf-8"))
    peak = usage.ru_maxrss * 1024  # kB on Linux
    return data, {"wall": wall, "cpu": usage.ru_utime + usage.ru_stime, "peak_bytes": peak}


def lexicon_from_csv(csv: Path, where: Path) -> Path:
    """``kb import table`` then ``kb ground``: the grounded lexicon of a CSV/TSV dictionary."""
    kb("import", "table", "--file", str(csv), "--out", str(where), "-q")
    grounded = where / "grounded.yaml"
    kb("ground", "--dictionary", str(where / "dictionary.yaml"), "--lexicon", str(grounded), "-q")
    return grounded


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("lexicon", type=Path, nargs="?", help="a grounded lexicon (kb ground)")
    parser.add_argument("--csv", type=Path, help="a CSV/TSV dictionary to import and ground")
    parser.add_argument("--grid", type=Path, default=GRID, help=f"readings [default: {GRID}]")
    parser.add_argument(
        "--levels", type=int, help="train only the first LEVELS levels (the config's levels)"
    )
    parser.add_argument("--out", type=Path, default=Path("runs/bench-dictionary"))
    parser.add_argument("--json", type=Path, help="also write every figure here")
    parser.add_argument(
        "--progress",
        type=Path,
        help="print instead the figures a run still going has kept so far in this directory "
        "(.NAME.progress beside its --out), and draw them to --figure",
    )
    parser.add_argument("--figure", type=Path, default=Path("depth.png"))
    args = parser.parse_args()
    if args.progress:
        so_far(args.lexicon, args.progress, args.figure)
        return
    if (args.lexicon is None) == (args.csv is None):
        parser.error("give a grounded lexicon or --csv FILE")
    args.out.mkdir(parents=True, exist_ok=True)
    lexicon = args.lexicon or lexicon_from_csv(args.csv, args.out / "lexicon")
    results = {}
    with tempfile.TemporaryDirectory() as scratch:
        for reading in load_grid(args.grid):
            config = Path(scratch) / f"{slug(reading.name, 'reading')}.yaml"
            settings = reading.config.model_dump(mode="json")
            if args.levels:
                settings["levels"] = args.levels
            config.write_text(yaml.safe_dump(settings))
            out = args.out / slug(reading.name, "reading")
            report, cost = measured(
                "train", str(lexicon), "--config", str(config), "--out", str(out), "--force",
                "-q", "--format", "json", str(Path(scratch) / "report.json"),
            )  # fmt: skip
            results[reading.name] = {"cost": cost, "report": report}
            print(f"{reading.name}: {cost['wall']:.0f} s wall, {cost['cpu']:.0f} s CPU", flush=True)
    print(table(results))
    print(f"\nload average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    if args.json:
        write_json(args.json, results)


def so_far(lexicon: Path, progress: Path, figure: Path) -> None:
    """The report of the levels a run still going has kept (no figures at the end yet; the
    forgetting curve so far), as ``kb train`` prints it, and its curves."""
    import kb
    from groundwork.cli.network import dictionary_text
    from net.figures import depth_figure
    from net.scale import overall

    base = kb.load([lexicon], require_motors=False)
    kept = json.loads((progress / "state.json").read_text(encoding="utf-8"))
    mine, control = kept["levels"]["transfer"], kept["levels"]["control"]
    curves = kept.get("curves", {})
    report = {
        "lexicon": {"name": base.lexicon.name},
        "words": len(base.names),
        "primitives": len(base.primitives),
        "config": kept["settings"]["config"],
        "seconds": kept["seconds"],
        "overall": overall(mine),
        "levels": mine,
        "forgetting": curves.get("transfer", []),
        "control": {
            "overall": overall(control),
            "levels": control,
            "forgetting": curves.get("control", []),
        },
    }
    print(dictionary_text(report))
    print(f"\n{len(mine)} of {len(base.levels)} levels kept, {kept['seconds']:.0f} s of training")
    depth_figure(report, figure)


def table(results: dict[str, dict]) -> str:
    """One row a reading: time and memory beside the targets, and the figures over the lexicon."""
    head = (
        "| reading | wall s | CPU s | peak GB | F1 | exact | discriminability | F1 at the end "
        "| control F1 | control exact | control discriminability |"
    )
    lines = [head, "|---" * 11 + "|"]
    for name, result in results.items():
        cost, report = result["cost"], result["report"]
        mine, control = report["overall"], report["control"]["overall"]
        lines.append(
            f"| {name} | {cost['wall']:.0f} | {cost['cpu']:.0f} | {cost['peak_bytes'] / 2**30:.2f} "
            f"| {mine['f1']:.3f} | {mine['exact']:.3f} | {mine['discriminability']:.3f} "
            f"| {mine['f1_at_end']:.3f} | {control['f1']:.3f} | {control['exact']:.3f} "
            f"| {control['discriminability']:.3f} |"
        )
    first = next(iter(results.values()))["report"]
    lines.append(
        f"\n{first['words']:,} words, {first['primitives']:,} primitives, "
        f"{len(first['levels'])} levels; targets {TARGET_SECONDS // 60} min and "
        f"{TARGET_BYTES / 2**30:.0f} GB"
    )
    return "\n".join(lines)


if __name__ == "__main__":
    main()
