"""How long ``kb evaluate`` takes: the paper's 14 words x N seeds on iCub, with 1 worker and
with 2, and the speed-up (issue 12).

    python benchmarks/bench_evaluate.py               # 14 words x 100 seeds (about 1,400 episodes)
    python benchmarks/bench_evaluate.py --seeds 10    # a smaller count on a loaded machine

Both runs must give the same report (checked and printed); the speed-up is the 1-worker wall
time over the 2-worker one (at most 2 on two cores; Ray's start and each worker loading its
robot are included, as a user waits for them).
"""

from __future__ import annotations

import argparse
import os

import kb
from groundwork.app.evaluate import evaluate
from sim.robots import ROBOTS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", choices=ROBOTS.names(), default="icub")
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--words", help="comma-separated words (default: all)")
    args = parser.parse_args()
    base = kb.load()
    words = args.words.split(",") if args.words else list(base.names)
    episodes = len(words) * args.seeds
    print(f"kb evaluate: {len(words)} words x {args.seeds} seeds = {episodes} episodes"
          f" on {args.robot}, {os.cpu_count()} cores")  # fmt: skip
    reports = {}
    for workers in (1, 2):
        report = evaluate(base, words, robot=args.robot, seeds=args.seeds, workers=workers)
        reports[workers] = report
        print(f"  {workers} worker{'s' * (workers > 1)}: {report.wall_time:8.1f} s wall,"
              f" {report.simulated_time:8.1f} s simulated,"
              f" {episodes / report.wall_time:5.2f} episodes/s")  # fmt: skip
    speedup = reports[1].wall_time / reports[2].wall_time
    same = reports[1].results() == reports[2].results()
    print(f"  speed-up with 2 workers: {speedup:.2f}x (at most 2); same report: {same}")
    achieved = sum(word.word_rate.successes for word in reports[1].words)
    print(f"  words achieved: {achieved}/{episodes}")
    for word in reports[1].words:
        for reason, count in word.failures.items():
            print(f"    {word.name}: {reason} ({count}x)")


if __name__ == "__main__":
    main()
