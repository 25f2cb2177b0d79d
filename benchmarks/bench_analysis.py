"""Benchmark of the grounding-depth analysis on WordNet 3.0 (about 147,000 lemmas).

    apt-get install -y wordnet-base                  # the database, in /usr/share/wordnet
    python benchmarks/bench_analysis.py              # import, analyse, ground, analyse again
    python benchmarks/bench_analysis.py --senses first --exact --out results.json
    python benchmarks/bench_analysis.py --ablation   # kernel and greedy set per importer switch
    python benchmarks/bench_analysis.py --graph old  # on the graph issue 13 was measured on
    python benchmarks/bench_analysis.py --pace-solver ./dfvs_heuristic --pace-seconds 120 600

Every step runs as a user runs it, the ``kb`` command in a fresh process, timed from outside:

1. ``kb import wordnet --out DIR``: the dictionary lexicon, with what the importer counted;
2. ``kb analyze --dictionary DIR --format json`` (``--repeat`` times, 2 by default): kernel,
   core, satellites, grounding set and its lower bound, with the time of each step inside and
   the CPU time of the process. Targets (issue 13), all senses: set <= 4,450, bound >= 4,000,
   the same on every run, <= 120 s on one core (CPU time: wall time on a loaded machine is
   longer); first senses with ``--exact``: proved minimum, or the gap, within 10 minutes;
3. ``kb ground --dictionary DIR --lexicon grounded.yaml``, then ``kb validate --no-motors`` on it;
4. ``kb analyze grounded.yaml --format json``: the grounding depth of every word of the
   lexicon that the grounding set makes of WordNet.

``--graph old`` imports with ``kb import wordnet --old-rules``: the importer's rules before issue
13's fixes, the graph the issue's figures were measured on (kernel 25,493, 45 words undefined;
its greedy set 4,633, 4,531 made minimal, 4,462 by a Galinier annealing in C in 120 s), and
prints those figures beside ours.

``--pace-solver PROGRAM`` compares the grounding set with a PACE 2022 solver's on the same
graph: ``kb graph --dictionary DIR --format pace`` writes the imported dictionary as a PACE
instance (``wordnet.gr``); ``kb analyze --dictionary wordnet.gr --solution ...`` solves it as
any ``.gr``; then PROGRAM reads it on its standard input as in PACE's heuristic track, gets
SIGTERM after each of ``--pace-seconds`` (it must then print its best set; SIGKILL 30 s later)
and every answer is checked: each a vertex of the graph, the graph without them acyclic. No
PACE solver ships with groundwork; any that follows the track's rules will do, e.g. the
heuristic-track solver of Langedal, Langguth & Manne (github.com/KennethLangedal/DFVS: build
``main_heuristic.cpp`` and ``src/*.cpp`` with ``g++ -std=c++17 -O3 -Iinclude``; with GCC 12 add
``-include cstddef -include cstdint -include limits -include functional -include tuple``).
Sizes are of feedback vertex sets (PACE's answer): the grounding set adds the words without a
definition (4 in WordNet today, 45 with ``--graph old``).

The published figures for comparison (Vincent-Lamarre et al. 2016, same method, their own
preprocessing): kernel about 10% of the dictionary, grounding set about 1%.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import networkx as nx

from kb.analysis.pace import read_pace

KB = [sys.executable, "-c", "from groundwork.cli import main; main()"]


def run(args: list[str]) -> tuple[float, str]:
    """Run ``kb ARGS`` in a fresh process; its wall time and standard output."""
    seconds, _, out = run_timed(args)
    return seconds, out


def run_timed(args: list[str]) -> tuple[float, float, str]:
    """Run ``kb ARGS`` in a fresh process; its wall time, CPU time and standard output."""
    start, before = time.perf_counter(), children_cpu()
    done = subprocess.run(
        [*KB, *args], capture_output=True, text=True, check=False, stdin=subprocess.DEVNULL
    )
    seconds, cpu = time.perf_counter() - start, children_cpu() - before
    if done.returncode != 0:
        sys.exit(f"kb {' '.join(args)} failed ({done.returncode}):\n{done.stderr}")
    return seconds, cpu, done.stdout


def children_cpu() -> float:
    """s of CPU (user and system) used so far by the finished child processes."""
    used = resource.getrusage(resource.RUSAGE_CHILDREN)
    return used.ru_utime + used.ru_stime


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
    parser.add_argument(
        "--pace-solver",
        type=Path,
        help="a PACE 2022 heuristic-track solver: compare its sets with ours on the same graph",
    )
    parser.add_argument(
        "--pace-seconds",
        type=float,
        nargs="+",
        default=[120.0, 600.0],
        help="when the solver gets SIGTERM, one run each (PACE's track: 600)",
    )
    parser.add_argument("--workdir", type=Path, help="keep the lexicons here (default: temp)")
    parser.add_argument("--out", type=Path, help="write every figure as JSON here")
    args = parser.parse_args()
    if not (args.wordnet_dir / "index.noun").is_file():
        sys.exit(f"no WordNet database in {args.wordnet_dir}: apt-get install -y wordnet-base")
    print(f"load average at the start: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as temporary:
        work = args.workdir or Path(temporary)
        if args.ablation:
            results = ablation(work, args)
        elif args.pace_solver:
            results = against_pace(work, args)
        else:
            results = bench(work, args)
    print(f"load average at the end: {os.getloadavg()[0]:.1f} (wall times grow with it, CPU "
          f"times and every count do not)")  # fmt: skip
    if args.out:
        args.out.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {args.out}")


def import_wordnet(dictionary: Path, args: argparse.Namespace) -> tuple[float, dict]:
    """``kb import wordnet`` into ``dictionary``: its wall time and counts."""
    seconds, out = run(
        ["import", "wordnet", "--wordnet-dir", str(args.wordnet_dir), "--senses", args.senses,
         "--out", str(dictionary), "--format", "json", "--quiet", *rules(args)]
    )  # fmt: skip
    return seconds, json.loads(out)


def bench(work: Path, args: argparse.Namespace) -> dict[str, object]:
    dictionary = work / "wordnet"
    limit = ["--exact"] if args.exact else []
    import_seconds, counts = import_wordnet(dictionary, args)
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
    ground_seconds, _ = run(["ground", "--dictionary", str(dictionary), "--lexicon", str(grounded),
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


def against_pace(work: Path, args: argparse.Namespace) -> dict[str, object]:
    """Our feedback vertex set and the PACE solver's, on the same ``.gr`` instance."""
    dictionary, instance = work / "wordnet", work / "wordnet.gr"
    _, counts = import_wordnet(dictionary, args)
    _, text = run(["graph", "--dictionary", str(dictionary), "--format", "pace"])
    instance.write_text(text, encoding="utf-8")
    graph = read_pace(instance)
    print(f"kb graph --dictionary --format pace (senses: {args.senses}, graph: {args.graph}): "
          f"{len(graph):,} vertices, {graph.number_of_edges():,} edges, "
          f"{counts['undefined']:,} without a definition")  # fmt: skip
    ours_file = work / "ours.txt"
    seconds, cpu, out = run_timed(["analyze", "--dictionary", str(instance), "--format", "json",
                                   "--quiet", "--solution", str(ours_file), "--force"])  # fmt: skip
    grounding = json.loads(out)["grounding_set"]
    ours = checked(graph, ours_file.read_text(encoding="utf-8"), "kb analyze")
    bound = grounding["lower_bound"] - grounding["undefined"]
    print(f"{'solver':<34}{'budget':>16}{'feedback set':>14}")
    print(f"{'kb analyze --dictionary (ours)':<34}{f'{cpu:.0f} s CPU':>16}{ours:>14,}"
          f"   (lower bound {bound:,})")  # fmt: skip
    theirs: list[dict[str, float]] = []
    results = {"vertices": len(graph), "edges": graph.number_of_edges(),
               "ours": {"size": ours, "cpu_seconds": cpu, "seconds": seconds,
                        "lower_bound": bound},
               "solver": str(args.pace_solver), "theirs": theirs}  # fmt: skip
    for budget in args.pace_seconds:
        cpu, answer = pace_run(args.pace_solver, instance, budget)
        size = checked(graph, answer, args.pace_solver.name)
        print(f"{args.pace_solver.name:<34}{f'SIGTERM at {budget:.0f} s':>16}{size:>14,}"
              f"   ({cpu:.0f} s CPU; {abs(size - ours):,} {'more' if size >= ours else 'fewer'} "
              "than ours)")  # fmt: skip
        theirs.append({"seconds": budget, "cpu_seconds": cpu, "size": size})
    return results


def pace_run(solver: Path, instance: Path, seconds: float) -> tuple[float, str]:
    """``solver`` on ``instance`` as PACE's heuristic track runs it: SIGTERM after
    ``seconds``, SIGKILL 30 s later; its CPU time and standard output."""
    before = children_cpu()
    with instance.open("rb") as stdin:
        process = subprocess.Popen([str(solver.resolve())], stdin=stdin, stdout=subprocess.PIPE,
                                   stderr=subprocess.DEVNULL, text=True)  # fmt: skip
        try:
            out, _ = process.communicate(timeout=seconds)
        except subprocess.TimeoutExpired:
            process.send_signal(signal.SIGTERM)
            try:
                out, _ = process.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                sys.exit(f"{solver} did not stop within 30 s of SIGTERM")
    return children_cpu() - before, out


def checked(graph: nx.DiGraph, answer: str, who: str) -> int:
    """The size of ``answer`` (one vertex a line), after checking that it is a feedback vertex
    set of ``graph``: each line a vertex, none twice, no cycle left without them."""
    chosen = answer.split()
    unknown = [v for v in chosen if v not in graph]
    if unknown or len(set(chosen)) != len(chosen):
        sys.exit(f"{who}'s answer names {len(unknown)} vertices not in the graph, or one twice")
    if not nx.is_directed_acyclic_graph(graph.subgraph(set(graph) - set(chosen))):
        sys.exit(f"{who}'s answer of {len(chosen):,} vertices leaves a cycle")
    return len(chosen)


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
