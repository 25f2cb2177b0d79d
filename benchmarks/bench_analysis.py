"""Benchmark of the grounding-depth analysis on WordNet 3.0 (about 147,000 lemmas).

    apt-get install -y wordnet-base                  # the database, in /usr/share/wordnet
    python benchmarks/bench_analysis.py              # import, analyse, ground, analyse again
    python benchmarks/bench_analysis.py --senses first --exact --out results.json
    python benchmarks/bench_analysis.py --ablation   # kernel and greedy set per importer switch
    python benchmarks/bench_analysis.py --graph old  # on the graph issue 13 was measured on

Every step runs as a user runs it, the ``kb`` command in a fresh process, timed from outside:

1. ``kb import wordnet --out DIR``: the dictionary lexicon, with what the importer counted;
2. ``kb analyze --dictionary DIR --format json`` (``--repeat`` times, 2 by default): kernel,
   core, satellites, grounding set and its lower bound, with the time of each step inside and
   the CPU time of the process. Targets (issue 13), all senses: set <= 4,450, bound >= 4,000,
   the same on every run, <= 120 s on one core (CPU time: wall time on a loaded machine is
   longer); first senses with ``--exact``: proved minimum, or the gap, within 10 minutes;
3. ``kb ground --dictionary DIR --out grounded.yaml``, then ``kb validate --no-motors`` on it;
4. ``kb analyze grounded.yaml --format json``: the grounding depth of every word of the
   lexicon that the grounding set makes of WordNet.

``--graph old`` imports with ``kb import wordnet --old-rules``: the importer's rules before issue
13's fixes, the graph the issue's figures were measured on (kernel 25,493, 45 words undefined;
its greedy set 4,633, 4,531 made minimal, 4,462 by a Galinier annealing in C in 120 s), and
prints those figures beside ours.

The published figures for comparison (Vincent-Lamarre et al. 2016, same method, their own
preprocessing): kernel about 10% of the dictionary, grounding set about 1%.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

KB = [sys.executable, "-c", "from kb.cli import main; main()"]


def run(args: list[str]) -> tuple[float, str]:
    """Run ``kb ARGS`` in a fresh process; its wall time and standard output."""
    seconds, _, out = run_timed(args)
    return seconds, out


def run_timed(args: list[str]) -> tuple[float, float, str]:
    """Run ``kb ARGS`` in a fresh process; its wall time, CPU time and standard output."""
    start = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(
        [*KB, *args], capture_output=True, text=True, check=False, stdin=subprocess.DEVNULL
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    seconds = time.perf_counter() - start
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if done.returncode != 0:
        sys.exit(f"kb {' '.join(args)} failed ({done.returncode}):\n{done.stderr}")
    return seconds, cpu, done.stdout


def rules(args: argparse.Namespace) -> list[str]:
    """The importer's switch for ``--graph``."""
    return ["--old-rules"] if args.graph == "old" else []


def share(part: int, whole: int) -> str:
    return f"{part:>8,}  {100 * part / whole:5.2f}%"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wordnet-dir", type=Path, default=Path("/usr/share/wordnet"))
    parser.add_argument("--senses", choices=["all", "first"], default="all")
    parser.add_argument("--exact", action="store_true", help="kb analyze --exact")
    parser.add_argument(
        "--graph",
        choices=["new", "old"],
        default="new",
        help="old: import with the rules before issue 13's fixes (kb import wordnet --old-rules)",
    )
    parser.add_argument("--repeat", type=int, default=2, help="runs of kb analyze (identical?)")
    parser.add_argument(
        "--ablation",
        action="store_true",
        help="only the importer switches' kernels and greedy sets",
    )
    parser.add_argument("--workdir", type=Path, help="keep the lexicons here (default: temp)")
    parser.add_argument("--out", type=Path, help="write every figure as JSON here")
    args = parser.parse_args()
    if not (args.wordnet_dir / "index.noun").is_file():
        sys.exit(f"no WordNet database in {args.wordnet_dir}: apt-get install -y wordnet-base")
    print(f"load average at the start: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as temporary:
        work = args.workdir or Path(temporary)
        results = ablation(work, args) if args.ablation else bench(work, args)
    print(f"load average at the end: {os.getloadavg()[0]:.1f} (wall times grow with it, CPU "
          f"times and every count do not)")  # fmt: skip
    if args.out:
        args.out.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {args.out}")


def bench(work: Path, args: argparse.Namespace) -> dict[str, object]:
    dictionary = work / "wordnet"
    limit = ["--exact"] if args.exact else []
    import_seconds, out = run(
        ["import", "wordnet", "--wordnet-dir", str(args.wordnet_dir), "--senses", args.senses,
         "--out", str(dictionary), "--format", "json", "--quiet", *rules(args)]
    )  # fmt: skip
    counts = json.loads(out)
    size = (dictionary / "wordnet.yaml").stat().st_size
    print(f"kb import wordnet (senses: {args.senses}, graph: {args.graph}): "
          f"{import_seconds:.1f} s, "
          f"{counts['words']:,} words, {counts['edges']:,} definition words, "
          f"{size / 1e6:.1f} MB")  # fmt: skip
    for key in ("lemmas", "unnamed_lemmas", "merged_lemmas", "undefined", "self_references",
                "collocations", "inflections_reduced", "unknown_tokens"):  # fmt: skip
        print(f"    {key:<22}{counts[key]:>10,}")

    runs = [run_timed(["analyze", "--dictionary", str(dictionary), "--format", "json",
                       "--quiet", *limit]) for _ in range(max(args.repeat, 1))]  # fmt: skip
    analyses = [json.loads(out) for _, _, out in runs]
    analysis = analyses[0]
    analyze_seconds, analyze_cpu = runs[0][0], runs[0][1]
    same = all(a["grounding_set"] == analysis["grounding_set"] | {"seconds": a["grounding_set"][
        "seconds"]} for a in analyses)  # fmt: skip
    words = analysis["words"]
    grounding = analysis["grounding_set"]
    print(f"kb analyze --dictionary{' --exact' if args.exact else ''}: {analyze_seconds:.1f} s "
          f"wall, {analyze_cpu:.1f} s CPU (target <= 120 s on one core"
          f"{'; 600 s with --exact' if args.exact else ''}); {len(runs)} runs, identical set and "
          f"bound: {'yes' if same else 'NO'}")  # fmt: skip
    print(f"    words          {words:>8,}")
    print(f"    kernel         {share(analysis['kernel']['size'], words)}")
    for part in ("core", "satellites"):
        print(f"    {part:<15}{share(analysis[part]['size'], words)}  "
              f"({analysis[part]['components']:,} components)")  # fmt: skip
    print(
        f"    grounding set  {share(grounding['size'], words)}  ({grounding['method']}, "
        f"lower bound {grounding['lower_bound']:,}, gap "
        f"{grounding['size'] - grounding['lower_bound']:,}, proven minimum: "
        f"{grounding['optimal']})"
    )
    if args.senses == "all":
        print(f"    targets (all senses): set <= 4,450: {grounding['size']:,} "
              f"({'met' if grounding['size'] <= 4450 else 'NOT met'}); bound >= 4,000: "
              f"{grounding['lower_bound']:,} "
              f"({'met' if grounding['lower_bound'] >= 4000 else 'NOT met'}); <= 120 s CPU: "
              f"{analyze_cpu:.0f} s ({'met' if analyze_cpu <= 120 else 'NOT met'})")  # fmt: skip
    if args.senses == "all" and args.graph == "old":
        print("    issue 13's figures on this graph: greedy 4,633, made minimal 4,531, a Galinier "
              f"annealing in C (120 s) 4,462; ours: {grounding['size']:,}")  # fmt: skip
    if args.senses == "first" and args.exact:
        verdict = "proven minimum" if grounding["optimal"] else f"gap {grounding['gap']:,}"
        print(f"    target (first senses, --exact): proven minimum or the gap within 10 minutes: "
              f"{verdict} in {analyze_seconds / 60:.1f} min wall, {analyze_cpu / 60:.1f} min "
              f"CPU ({'met' if analyze_seconds <= 600 else 'NOT met'})")  # fmt: skip
    print(f"    {grounding['reduced_components']:,} strongly connected components after the "
          f"rules, {grounding['components_solved_exactly']:,} solved to optimality")  # fmt: skip
    for part in grounding["per_component"][:3]:
        print(f"      component of {part['words']:,} words: set {part['set']:,}, bound "
              f"{part['lower_bound']:,}, gap {part['set'] - part['lower_bound']:,}")  # fmt: skip
    print(f"    greedy {grounding['greedy']:,} -> annealed {grounding['annealed']:,} -> "
          f"swapped {grounding['swapped']:,} -> {grounding['redundant']:,} redundant words "
          f"removed; bound by round "
          f"{grounding['bounds']}; safety stop hit: {grounding['hit_time_limit']}")  # fmt: skip
    print(f"    largest strongly connected component {analysis['largest_component']:,}; "
          f"reduction rules leave {grounding['reduced_words']:,} words, "
          f"{grounding['reduced_edges']:,} edges; {grounding['rounds']} integer programs, "
          f"{grounding['cycles']:,} cycle constraints")  # fmt: skip
    print(f"    curriculum: {len(analysis['curriculum'])} levels")
    steps = ", ".join(f"{k} {v:.1f} s" for k, v in analysis["seconds"].items())
    print(f"    steps: {steps}")

    grounded = work / "grounded.yaml"
    ground_seconds, _ = run(["ground", "--dictionary", str(dictionary), "--out", str(grounded),
                             "--quiet", *limit])  # fmt: skip
    validate_seconds, out = run(["validate", "--no-motors", str(grounded)])
    print(f"kb ground: {ground_seconds:.1f} s; kb validate --no-motors: {validate_seconds:.1f} s "
          f"({out.strip().splitlines()[-1]})")  # fmt: skip

    depth_seconds, out = run(["analyze", str(grounded), "--format", "json", "--quiet"])
    depth = json.loads(out)
    deepest = max(depth["per_word"], key=lambda w: w["level"])
    print(f"kb analyze (grounded WordNet as a lexicon): {depth_seconds:.1f} s, "
          f"{len(depth['levels'])} levels, deepest {deepest['word']} at {deepest['level_name']}, "
          f"largest expansion {max(w['expansion_size'] for w in depth['per_word']):.3g} "
          f"primitives")  # fmt: skip
    return {
        "senses": args.senses,
        "import": {"seconds": import_seconds, "bytes": size, **counts},
        "analyze_dictionary": {
            "seconds": analyze_seconds,
            "cpu_seconds": analyze_cpu,
            "runs": len(runs),
            "identical": same,
            "steps": analysis["seconds"],
            "words": words,
            **{p: analysis[p]["size"] for p in ("undefined", "kernel", "core", "satellites")},
            "core_components": analysis["core"]["components"],
            "satellite_components": analysis["satellites"]["components"],
            "largest_component": analysis["largest_component"],
            "grounding_set": {k: v for k, v in grounding.items() if k != "words"},
            "levels": len(analysis["curriculum"]),
        },
        "ground": {"seconds": ground_seconds, "validate_seconds": validate_seconds},
        "analyze_grounded": {"seconds": depth_seconds, "levels": len(depth["levels"])},
    }


def ablation(work: Path, args: argparse.Namespace) -> dict[str, object]:
    """The kernel, and the greedy set, of WordNet under each of the importer's switches."""
    switches = {"default": [], "--first-clause": ["--first-clause"],
                "--no-multiword": ["--no-multiword"],
                "both": ["--first-clause", "--no-multiword"]}  # fmt: skip
    results: dict[str, object] = {}
    print(f"senses: {args.senses}")
    print(f"{'switches':<16}{'edges':>11}{'kernel':>9}{'share':>8}{'greedy set':>12}")
    for label, extra in switches.items():
        out = work / label.strip("-")
        _, imported = run(["import", "wordnet", "--wordnet-dir", str(args.wordnet_dir),
                           "--senses", args.senses, "--out", str(out), "--format", "json",
                           "--quiet", "--force", *rules(args), *extra])  # fmt: skip
        _, analysed = run(["analyze", "--dictionary", str(out), "--format", "json", "--quiet",
                           "--moves", "0", "--rounds", "0"])  # fmt: skip
        data, counts = json.loads(analysed), json.loads(imported)
        kernel, grounding = data["kernel"], data["grounding_set"]
        print(f"{label:<16}{counts['edges']:>11,}{kernel['size']:>9,}"
              f"{100 * kernel['share']:>7.1f}%{grounding['size']:>12,}")  # fmt: skip
        results[label] = {"edges": counts["edges"], "kernel": kernel["size"],
                          "greedy": grounding["size"]}  # fmt: skip
    return results


if __name__ == "__main__":
    main()
