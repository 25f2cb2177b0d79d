"""Benchmark of the grounding-depth analysis on WordNet 3.0 (about 147,000 lemmas).

    apt-get install -y wordnet-base                  # the database, in /usr/share/wordnet
    python benchmarks/bench_analysis.py              # import, analyse, ground, analyse again
    python benchmarks/bench_analysis.py --senses first --time-limit 60 --out results.json

Every step runs as a user runs it, the ``kb`` command in a fresh process, timed from outside:

1. ``kb import wordnet --out DIR``: the dictionary lexicon, with what the importer counted;
2. ``kb analyze --dictionary DIR --format json``: kernel, core, satellites, grounding set and
   its lower bound, with the time of each step inside (loading, kernel, core, grounding set,
   curriculum). Target (issue 5): under 60 s, the grounding set within its default budget;
3. ``kb ground --dictionary DIR --out grounded.yaml``, then ``kb validate --no-motors`` on it;
4. ``kb analyze grounded.yaml --format json``: the grounding depth of every word of the
   lexicon that the grounding set makes of WordNet.

The published figures for comparison (Vincent-Lamarre et al. 2016, same method, their own
preprocessing): kernel about 10% of the dictionary, grounding set about 1%.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

KB = [sys.executable, "-c", "from kb.cli import main; main()"]


def run(args: list[str]) -> tuple[float, str]:
    """Run ``kb ARGS`` in a fresh process; its wall time and standard output."""
    start = time.perf_counter()
    done = subprocess.run(
        [*KB, *args], capture_output=True, text=True, check=False, stdin=subprocess.DEVNULL
    )
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"kb {' '.join(args)} failed ({done.returncode}):\n{done.stderr}")
    return seconds, done.stdout


def share(part: int, whole: int) -> str:
    return f"{part:>8,}  {100 * part / whole:5.2f}%"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wordnet-dir", type=Path, default=Path("/usr/share/wordnet"))
    parser.add_argument("--senses", choices=["all", "first"], default="all")
    parser.add_argument("--time-limit", type=float, default=None, help="kb's default if unset")
    parser.add_argument("--workdir", type=Path, help="keep the lexicons here (default: temp)")
    parser.add_argument("--out", type=Path, help="write every figure as JSON here")
    args = parser.parse_args()
    if not (args.wordnet_dir / "index.noun").is_file():
        sys.exit(f"no WordNet database in {args.wordnet_dir}: apt-get install -y wordnet-base")
    with tempfile.TemporaryDirectory() as temporary:
        work = args.workdir or Path(temporary)
        results = bench(work, args)
    if args.out:
        args.out.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {args.out}")


def bench(work: Path, args: argparse.Namespace) -> dict[str, object]:
    dictionary = work / "wordnet"
    limit = [] if args.time_limit is None else ["--time-limit", str(args.time_limit)]
    import_seconds, out = run(
        ["import", "wordnet", "--wordnet-dir", str(args.wordnet_dir), "--senses", args.senses,
         "--out", str(dictionary), "--format", "json", "--quiet"]
    )  # fmt: skip
    counts = json.loads(out)
    size = (dictionary / "wordnet.yaml").stat().st_size
    print(f"kb import wordnet (senses: {args.senses}): {import_seconds:.1f} s, "
          f"{counts['words']:,} words, {counts['edges']:,} definition words, "
          f"{size / 1e6:.1f} MB")  # fmt: skip
    for key in ("lemmas", "unnamed_lemmas", "merged_lemmas", "undefined", "self_references",
                "collocations", "inflections_reduced", "unknown_tokens"):  # fmt: skip
        print(f"    {key:<22}{counts[key]:>10,}")

    analyze_seconds, out = run(["analyze", "--dictionary", str(dictionary), "--format", "json",
                                "--quiet", *limit])  # fmt: skip
    analysis = json.loads(out)
    words = analysis["words"]
    grounding = analysis["grounding_set"]
    print(f"kb analyze --dictionary: {analyze_seconds:.1f} s (target < 60 s)")
    print(f"    words          {words:>8,}")
    print(f"    kernel         {share(analysis['kernel']['size'], words)}")
    for part in ("core", "satellites"):
        print(f"    {part:<15}{share(analysis[part]['size'], words)}  "
              f"({analysis[part]['components']:,} components)")  # fmt: skip
    print(f"    grounding set  {share(grounding['size'], words)}  ({grounding['method']}, "
          f"lower bound {grounding['lower_bound']:,}, gap "
          f"{grounding['size'] - grounding['lower_bound']:,})")  # fmt: skip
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


if __name__ == "__main__":
    main()
