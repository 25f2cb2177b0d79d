"""Time of the readings grid (``kb replicate --readings``) beside its target, on one core.

    python benchmarks/bench_readings.py                  # the default grid, 1,000 seeds
    python benchmarks/bench_readings.py --seeds 100      # a quick look (scaled to 1,000)
    python benchmarks/bench_readings.py --grid my-grid.yaml \
        --lexicon lexicon/examples/stramandinoli2011-original.yaml

Target (issue 11): the default grid over at least 1,000 seeds a reading in under 5 minutes
on one core. Readings that differ only in how they are measured share a training run, so the
cost is that of the grid's training runs; an iteration-as-sweep run presents every pattern of
the level per iteration and costs as many plain runs as the levels have patterns on average.
Printed: each training run's seconds (wall clock and this process's CPU time: on a loaded
machine the CPU time is what one quiet core would take) and its cost in plain runs, the total
(scaled to 1,000 seeds when fewer are asked, since time is linear in the seeds), beside the
target, then the readings table itself (``net.report.readings_text``).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import torch

import kb
from groundwork.app.readings import replicate_readings
from groundwork.files import write_text
from net.readings import Reading, grid, load_grid
from net.report import markdown, readings_text

TARGET_SECONDS = 300.0
TARGET_SEEDS = 1000


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=TARGET_SEEDS)
    parser.add_argument("--grid", type=Path, help="a YAML grid (default: the default grid)")
    parser.add_argument("--lexicon", type=Path, action="append", help="lexicon file(s)")
    parser.add_argument("--restarts", type=int, default=0, help="restart budget per seed")
    parser.add_argument("--json", type=Path, help="also write the readings report here")
    args = parser.parse_args()
    torch.set_num_threads(1)
    base = kb.load(args.lexicon)
    readings = load_grid(args.grid) if args.grid else grid()
    timings: list[tuple[Reading, int, float, float]] = []
    clock = [time.perf_counter(), time.process_time()]

    def lap() -> None:
        now = [time.perf_counter(), time.process_time()]
        if timings:
            last, planned, _, _ = timings[-1]
            timings[-1] = (last, planned, now[0] - clock[0], now[1] - clock[1])
        clock[:] = now

    def started(reading: Reading, iterations: int) -> None:
        lap()
        timings.append((reading, iterations, 0.0, 0.0))

    replicate_readings(kb.load(args.lexicon), readings[:1], range(2), iterations=200)  # warm
    began, cpu = time.perf_counter(), time.process_time()
    report = replicate_readings(
        base, readings, range(args.seeds), restarts=args.restarts, started=started
    )
    total, total_cpu = time.perf_counter() - began, time.process_time() - cpu
    lap()
    plain = 3 * 30_000
    rows = [
        [reading.name, f"{planned / plain:.1f}", f"{seconds:.1f}", f"{cpu_seconds:.1f}"]
        for reading, planned, seconds, cpu_seconds in timings
    ]
    scale = TARGET_SEEDS / args.seeds
    print(f"# The readings grid: {len(readings)} readings, {len(timings)} training runs, "
          f"{args.seeds} seeds each\n")  # fmt: skip
    header = ["training run (first reading)", "cost in plain runs", "seconds", "CPU seconds"]
    print(markdown(header, rows))
    print(
        f"\ntotal {total:.1f} s wall, {total_cpu:.1f} s CPU for {args.seeds} seeds; at "
        f"{TARGET_SEEDS} seeds {total * scale:.1f} s wall, {total_cpu * scale:.1f} s CPU; "
        f"target < {TARGET_SECONDS:.0f} s on one core "
        f"({'met' if total_cpu * scale < TARGET_SECONDS else 'NOT met'} by the CPU time)\n"
    )
    data = report.as_dict()
    print(readings_text(data))
    if args.json:
        write_text(args.json, json.dumps(data, indent=2) + "\n")


if __name__ == "__main__":
    main()
