"""Speed of the training engine beside a naive per-sample torch loop, in one run, on one core.

    python benchmarks/bench_net.py                       # the whole benchmark (~2 minutes)
    python benchmarks/bench_net.py --seeds 1,10 --sizes 14 --naive-iterations 5000
    python benchmarks/bench_net.py --json benchmarks/results/net.json

The paper's curriculum is 3 levels x 30,000 iterations (BG, HG1, HG2, grounding transfer
between them). Measured, with ``torch.set_num_threads(1)`` and numba's single-threaded kernel:

- the naive loop: ``nn.Sequential`` (Linear, Sigmoid, Linear, Sigmoid) in float64,
  ``optim.SGD(lr=0.2, momentum=0.9)``, one ``backward()`` per pattern, the same curriculum;
- ``net.train`` for 1, 10, 100 and 1000 seeds of that curriculum (issue 3 targets: one run
  under 1 s; 100 seeds under 5 s, aim 2 s, at least 100x the naive loop's throughput), beside
  the same update batched over seeds in numpy array operations (what numba replaced) and the
  floor of the arithmetic: the operations of a seed-iteration (``flops_per_iteration``) at
  this core's peak measured in the same run (``peak_flops``);
- ``net.train`` on lexicons of 14, 1,000 and 10,000 words (8 primitives, the rest defined
  words over two higher levels), one seed: the cost of an iteration should not grow with the
  vocabulary. Timed without and with the RMSE curves, whose probes cover every pattern
  learned so far and so do grow with it.

Times are the best of ``--repeat`` runs (one run for the long ones); the first call, which
loads the compiled kernels from numba's cache (or compiles them), is timed apart.

``--part recurrent`` times the recurrent network (issue 10): one seed of the paper's
curriculum (target < 1 s), 100 seeds batched (target < 20 s), and the cost of an iteration
against the 2011 kernel's and a plain per-sample torch loop of the same network (``RecurrentNet``,
teacher-forced, ``optim.SGD``), all in the same run. ``--part command`` times ``kb train
--seeds 1`` as a user runs it, a whole process (target <= 1 s), beside the bare
``python -c "import kb"`` of the same run, its first run with an empty cache, and ``kb cache
warm`` into an empty cache (the README's install line) followed by a first run (last measured,
loaded machine, CPU: 36.7 s, then 0.97 s, target <= 1 s; docs/network.md). ``--part
workers`` times 1,000 seeds in one process and in two (issue 14: <= 10 s). On a machine shared
with other work, every figure is the minimum of ``--repeat`` runs; the load average is printed
and recorded. ``--compare OLD.json`` prints every figure of an earlier ``--json`` (the code
before a change, run the same way) beside this run's.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch
from numba import njit
from torch import nn

import kb
import net
from net import kernel
from net.report import markdown
from net.transfer import COMBINE, ground_directly

PAPER_PRIMITIVES = ("PUSH", "PULL", "GRASP", "RELEASE", "STOP", "SMILE", "FROWN", "NEUTRAL")

SEED_TARGETS = {1: "<= 0.025", 1000: "<= 10"}
"""Issue 14: one seed no slower than before the SIMD lanes (0.023 s), 1,000 in 10 s a core."""

EXP_FLOPS = 24
"""Floating-point operations of the kernel's exponential (``net.kernel._exp``): clamping (2),
reduction (7: scaling, rounding, two products and differences), 6 Horner steps (12), the
three products by 2^(j/32) and 2^m (3)."""


def flops_per_iteration(hidden: int = 8, outputs: int = 8, probe_words: int = 14) -> float:
    """Floating-point operations of one seed-iteration of the 2011 network's update, as the
    kernel does it: bringing the word's row up (3 H), hidden layer (H (4 + exp)), output layer
    (2 P H + P (3 + exp)), output deltas (5 P), back-propagation and update of the output
    weights in one pass (7 P H), hidden deltas (4 H), biases (4 (H + P)), the row's update
    (4 H), and the RMSE probes every 100 iterations (each probe word: 3 H + a forward pass +
    3 P)."""
    h, p = hidden, outputs
    forward = h * (4 + EXP_FLOPS) + 2 * p * h + p * (3 + EXP_FLOPS)
    step = 3 * h + forward + 5 * p + 7 * p * h + 4 * h + 4 * (h + p) + 4 * h
    probes = probe_words * (3 * h + forward + 3 * p) / 100
    return step + probes


@njit(error_model="numpy")
def _multiply_add(x: np.ndarray, a: float, b: float, rounds: int) -> None:
    """x <- a x + b, 8 times, on 8 independent rows: enough independent work to keep both of a
    core's floating-point units busy, the columns in SIMD registers."""
    for _ in range(rounds):
        for i in range(x.shape[1]):
            v0, v1, v2, v3 = x[0, i], x[1, i], x[2, i], x[3, i]
            v4, v5, v6, v7 = x[4, i], x[5, i], x[6, i], x[7, i]
            for _ in range(8):
                v0, v1, v2, v3 = v0 * a + b, v1 * a + b, v2 * a + b, v3 * a + b
                v4, v5, v6, v7 = v4 * a + b, v5 * a + b, v6 * a + b, v7 * a + b
            x[0, i], x[1, i], x[2, i], x[3, i] = v0, v1, v2, v3
            x[4, i], x[5, i], x[6, i], x[7, i] = v4, v5, v6, v7


def peak_flops(repeat: int = 7) -> float:
    """This core's measured float64 rate on the kernel's kind of arithmetic, in operations a
    second of CPU time (so another job on the machine does not count against it): multiplies
    and adds compiled as the kernel is (numba, no fused multiply-add, SIMD), on an array in
    the first-level cache; the best of ``repeat`` runs."""
    x = np.ones((8, 256))
    rounds = 2000
    _multiply_add(x, 0.999, 0.001, 1)
    times = []
    for _ in range(repeat):
        started = time.process_time()
        _multiply_add(x, 0.999, 0.001, rounds)
        times.append(time.process_time() - started)
    return 2 * 8 * x.size * rounds / min(times)


def naive_curriculum(base: kb.KnowledgeBase, config: net.TrainingConfig, seed: int) -> float:
    """The whole curriculum with a textbook torch loop; returns seconds."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    words, primitives = base.names, [word.name for word in base.primitives]
    model = nn.Sequential(
        nn.Linear(len(words), config.hidden),
        nn.Sigmoid(),
        nn.Linear(config.hidden, len(primitives)),
        nn.Sigmoid(),
    ).double()
    for parameter in model.parameters():
        nn.init.uniform_(parameter, -config.init_range, config.init_range)

    def localist(*units: int) -> torch.Tensor:
        inputs = torch.zeros(len(units), len(words), dtype=torch.float64)
        inputs[range(len(units)), units] = 1.0
        return inputs

    started = time.perf_counter()
    for level in base.levels:
        units = [base.index(word) for word in level.words]
        if level.index == 0:
            targets = torch.from_numpy(ground_directly(base, level.words))
        else:
            with torch.no_grad():
                described = [
                    [base.index(used) for used in base[w].description] for w in level.words
                ]
                combine = COMBINE[config.combine]
                combined = [
                    combine(model(localist(*d)).numpy(), config.threshold) for d in described
                ]
            targets = torch.from_numpy(np.stack(combined))
        sgd = torch.optim.SGD(model.parameters(), lr=config.learning_rate, momentum=config.momentum)
        order = np.concatenate(
            [rng.permutation(len(units)) for _ in range(-(-config.iterations // len(units)))]
        )[: config.iterations]
        for pattern in order.tolist():
            sgd.zero_grad()
            loss = 0.5 * ((model(localist(units[pattern]))[0] - targets[pattern]) ** 2).sum()
            loss.backward()
            sgd.step()
    return time.perf_counter() - started


def ours(base: kb.KnowledgeBase, config: net.TrainingConfig, n_seeds: int, repeat: int) -> float:
    """Best time of ``net.train`` over ``repeat`` runs of ``n_seeds`` seeds."""
    return ours_cpu(base, config, n_seeds, repeat)[0]


def ours_cpu(
    base: kb.KnowledgeBase, config: net.TrainingConfig, n_seeds: int, repeat: int
) -> tuple[float, float]:
    """Best wall-clock time and best CPU time of this process (what other jobs on the machine
    do not inflate as much) of ``net.train`` over ``repeat`` runs of ``n_seeds`` seeds."""
    wall, cpu = float("inf"), float("inf")
    for _ in range(repeat):
        started, cpu_started = time.perf_counter(), time.process_time()
        net.train(base, config, seeds=range(n_seeds))
        wall = min(wall, time.perf_counter() - started)
        cpu = min(cpu, time.process_time() - cpu_started)
    return wall, cpu


def numpy_batched_us(n_seeds: int, config: net.TrainingConfig, iterations: int = 3000) -> float:
    """µs an iteration of the same update batched over seeds in numpy array operations (the
    engine numba replaced): BG of the paper's 14 x 8 x 8 network, dense momentum."""
    rng = np.random.default_rng(0)
    n, h, p, v = n_seeds, config.hidden, 8, 14
    weights = [rng.uniform(-0.5, 0.5, shape) for shape in ((n, h, v), (n, h), (n, p, h), (n, p))]
    velocities = [np.zeros_like(w) for w in weights]
    targets, nets = np.eye(p), np.arange(n)
    words = rng.integers(0, p, (iterations, n))
    lr, momentum = config.learning_rate, config.momentum
    started = time.perf_counter()
    for word in words:
        w1, b1, w2, b2 = weights
        hidden = 1.0 / (1.0 + np.exp(-(w1[nets, :, word] + b1)))
        output = 1.0 / (1.0 + np.exp(-(np.einsum("nph,nh->np", w2, hidden) + b2)))
        delta_out = (output - targets[word]) * output * (1.0 - output)
        delta_hidden = np.einsum("nph,np->nh", w2, delta_out) * hidden * (1.0 - hidden)
        grad_w1 = np.zeros_like(w1)
        grad_w1[nets, :, word] = delta_hidden
        grads = (grad_w1, delta_hidden, delta_out[:, :, None] * hidden[:, None, :], delta_out)
        for weight, velocity, grad in zip(weights, velocities, grads, strict=True):
            velocity *= momentum
            velocity += grad
            weight -= lr * velocity
    return 1e6 * (time.perf_counter() - started) / iterations


def synthetic_lexicon(n_words: int, seed: int = 0) -> kb.KnowledgeBase:
    """The paper's 8 primitives and ``n_words - 8`` defined words: half at HG1 (2-3
    primitives), half at HG2 (an HG1 word and 1-2 primitives)."""
    rng = random.Random(seed)
    n_defined = n_words - len(PAPER_PRIMITIVES)
    hg1 = [f"W{i:05d}" for i in range(n_defined // 2)]
    hg2 = [f"W{i:05d}" for i in range(len(hg1), n_defined)]
    lines = ["primitives:"] + [f"  {p}: {p.lower()}" for p in PAPER_PRIMITIVES] + ["words:"]
    for name in hg1:
        lines.append(f"  {name}: {' and '.join(rng.sample(PAPER_PRIMITIVES, rng.randint(2, 3)))}")
    for name in hg2:
        parts = [rng.choice(hg1), *rng.sample(PAPER_PRIMITIVES, rng.randint(1, 2))]
        lines.append(f"  {name}: {' and '.join(parts)}")
    return kb.loads("\n".join(lines) + "\n")


def best(work, repeat: int) -> float:
    """The least time of ``repeat`` calls of ``work``."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        work()
        times.append(time.perf_counter() - started)
    return min(times)


def torch_recurrent_us(config: net.TrainingConfig, iterations: int = 600) -> float:
    """µs an iteration of the recurrent network trained the textbook way: ``RecurrentNet``
    unrolled by autograd, one sequence (5 steps, GIVE-long) a pattern, ``optim.SGD``."""
    from net.recurrent_model import RecurrentNet

    paper = kb.load()
    model = RecurrentNet(paper.names, [w.name for w in paper.primitives], config)
    for parameter in model.parameters():
        torch.nn.init.uniform_(parameter, -config.init_range, config.init_range)
    sgd = torch.optim.SGD(model.parameters(), lr=config.learning_rate, momentum=config.momentum)
    rng = np.random.default_rng(0)
    inputs = torch.eye(len(paper.names), dtype=torch.float64)
    targets = torch.from_numpy(rng.random((len(paper.names), 5, len(paper.primitives) + 1)))
    words = rng.integers(0, len(paper.names), iterations).tolist()
    started = time.perf_counter()
    for word in words:
        sgd.zero_grad()
        target = targets[word][None]
        output = model(inputs[word][None], 5, target)
        loss = 0.5 * ((output - target) ** 2).sum()
        loss.backward()
        sgd.step()
    return 1e6 * (time.perf_counter() - started) / iterations


def recurrent_part(repeat: int) -> dict[str, object]:
    """The recurrent network's figures, beside the 2011 kernel's and torch's of the same run,
    in wall-clock and CPU seconds of this process (the least of ``repeat``; one run of 100)."""
    paper = kb.load()
    recurrent, mlp = net.TrainingConfig(model="recurrent"), net.TrainingConfig()
    for n in kernel.WIDTHS:  # load (or compile) every width's kernels first
        net.train(paper, recurrent.model_copy(update={"iterations": 10}), seeds=range(n))
    steps = len(paper.levels) * recurrent.iterations
    one, one_cpu = ours_cpu(paper, recurrent, 1, repeat)
    hundred, hundred_cpu = ours_cpu(paper, recurrent, 100, 1)
    mlp_one, mlp_one_cpu = ours_cpu(paper, mlp, 1, repeat)
    mlp_hundred, mlp_hundred_cpu = ours_cpu(paper, mlp, 100, 1)
    torch_us = torch_recurrent_us(recurrent)
    per_iteration = [1e6 * t / steps / 100 for t in (hundred, hundred_cpu, mlp_hundred_cpu)]
    rows = [
        ["one seed of the paper's curriculum: s", one, one_cpu, "< 1", mlp_one_cpu],
        ["100 seeds batched: s", hundred, hundred_cpu, "< 20", mlp_hundred_cpu],
        ["µs a seed-iteration (100 seeds)", *per_iteration[:2], "—", per_iteration[2]],
        ["torch per-sample loop: µs an iteration", torch_us, "—", "—", "—"],
        ["speed-up over the torch loop (wall)", torch_us / (1e6 * one / steps), "—", "—", "—"],
    ]
    rows = [[f"{x:.3f}" if isinstance(x, float) else x for x in row] for row in rows]
    print("\n## The recurrent network (rehearsal, 16 hidden), beside the 2011 kernel\n")
    header = ["figure", "recurrent (wall)", "recurrent (CPU)", "target", "2011 network (CPU)"]
    print(markdown(header, rows))
    return {
        "one_seed_seconds": one,
        "one_seed_cpu_seconds": one_cpu,
        "hundred_seeds_seconds": hundred,
        "hundred_seeds_cpu_seconds": hundred_cpu,
        "mlp_one_seed_seconds": mlp_one,
        "mlp_one_seed_cpu_seconds": mlp_one_cpu,
        "mlp_hundred_seeds_seconds": mlp_hundred,
        "mlp_hundred_seeds_cpu_seconds": mlp_hundred_cpu,
        "torch_loop_us_per_iteration": torch_us,
    }


def command_part(repeat: int) -> dict[str, object]:
    """``kb train --seeds 1`` end to end, beside the bare import of kb in the same run; and the
    very first run, with an empty cache (the compiled kernels compiled and written). Each in
    wall-clock seconds and in CPU seconds of the process (what another job on the machine does
    not inflate), the least of ``repeat`` runs."""
    command = Path(sys.executable).with_name("kb")  # the console script pip installed

    def run(args: list[object], env: dict[str, str] | None = None) -> tuple[float, float]:
        before, started = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        subprocess.run(args, check=True, capture_output=True, env=env)
        after, wall = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter() - started
        return wall, (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)

    def train(env: dict[str, str] | None = None) -> tuple[float, float]:
        with tempfile.TemporaryDirectory() as folder:
            return run([command, "train", "--seeds", "1", "-q", "--out", f"{folder}/run"], env)

    def cold() -> tuple[float, float]:
        with tempfile.TemporaryDirectory() as cache:
            return train(os.environ | {"GROUNDWORK_CACHE": cache})

    def installed() -> tuple[float, float, float, float]:
        """``kb cache warm`` into an empty cache (as the README's install line), then the
        first ``kb train --seeds 1``."""
        with tempfile.TemporaryDirectory() as cache:
            env = os.environ | {"GROUNDWORK_CACHE": cache}
            return *run([command, "cache", "warm", "-q"], env), *train(env)

    def least(work, times: int) -> tuple[float, float]:
        runs = [work() for _ in range(times)]
        return min(wall for wall, _ in runs), min(cpu for _, cpu in runs)

    train()  # the compiled kernels into numba's cache, if they are not there yet
    seconds, cpu = least(train, repeat)
    floor, floor_cpu = least(lambda: run([sys.executable, "-c", "import kb"]), repeat)
    first, first_cpu = least(cold, 1)
    warm, warm_cpu, after, after_cpu = installed()
    rows = [
        ["kb train --seeds 1: s", f"{seconds:.2f}", f"{cpu:.2f}", "<= 1", f"{floor:.2f}"],
        ["the same, first run (empty cache): s", f"{first:.2f}", f"{first_cpu:.2f}", "—", "—"],
        ["kb cache warm, empty cache: s", f"{warm:.2f}", f"{warm_cpu:.2f}", "—", "—"],
        ["then the first kb train --seeds 1: s", f"{after:.2f}", f"{after_cpu:.2f}", "<= 1", "—"],
        ["python -c 'import kb' alone: s", f"{floor:.2f}", f"{floor_cpu:.2f}", "—", "—"],
    ]
    print("\n## kb train --seeds 1, a whole process\n")
    print(markdown(["figure", "wall clock", "CPU", "target", "import kb (wall)"], rows))
    return {
        "kb_train_seconds": seconds,
        "kb_train_cpu_seconds": cpu,
        "import_kb_seconds": floor,
        "import_kb_cpu_seconds": floor_cpu,
        "first_run_seconds": first,
        "first_run_cpu_seconds": first_cpu,
        "cache_warm_seconds": warm,
        "cache_warm_cpu_seconds": warm_cpu,
        "first_run_after_warm_seconds": after,
        "first_run_after_warm_cpu_seconds": after_cpu,
    }


def workers_part(peak: float, n_seeds: int = 1000) -> dict[str, object]:
    """``n_seeds`` seeds of the paper's curriculum in one process and shared by two
    (``--workers 2``), beside the issue's target (10 s) and the floor of the arithmetic at
    this core's measured peak (``peak`` operations a second); the runs are checked identical."""
    paper, config = kb.load(), net.TrainingConfig()
    net.train(paper, config.model_copy(update={"iterations": 10}), seeds=[0])
    times, runs, cpu = {}, {}, 0.0
    for workers in (1, 2):
        started, cpu_started = time.perf_counter(), time.process_time()
        runs[workers] = net.train(paper, config, seeds=range(n_seeds), workers=workers)
        times[workers] = time.perf_counter() - started
        if workers == 1:
            cpu = time.process_time() - cpu_started
    same = all(np.array_equal(runs[1].weights[k], runs[2].weights[k]) for k in runs[1].weights)
    same = same and all(
        np.array_equal(a.curves, b.curves)
        for a, b in zip(runs[1].levels, runs[2].levels, strict=True)
    )
    steps = len(paper.levels) * config.iterations * n_seeds
    floor_us = 1e6 * flops_per_iteration() / peak
    rows = [
        [
            f"{w} process{'es' * (w > 1)}",
            f"{t:.1f}",
            "<= 10",
            f"{steps * floor_us / 1e6 / w:.1f}",
            f"{1e6 * t / steps:.3f}",
            f"{floor_us:.3f}",
        ]
        for w, t in times.items()
    ]
    rows.append(
        [
            "1 process, CPU time",
            f"{cpu:.1f}",
            "<= 10",
            f"{steps * floor_us / 1e6:.1f}",
            f"{1e6 * cpu / steps:.3f}",
            f"{floor_us:.3f}",
        ]
    )
    print(f"\n## {n_seeds:,} seeds of the paper's curriculum (identical: {same})\n")
    print(
        f"floor: {flops_per_iteration():.0f} operations a seed-iteration at the measured peak "
        f"{peak / 1e9:.1f} GFLOP/s a core\n"
    )
    header = ["", "seconds", "target", "floor: s", "µs a seed-iteration", "floor: µs"]
    print(markdown(header, rows))
    return {
        "seconds": times,
        "cpu_seconds_one_process": cpu,
        "identical": same,
        "floor_us_per_seed_iteration": floor_us,
    }


def compare(before: dict[str, object], after: dict[str, object]) -> None:
    """Every figure of an earlier run (``--json`` of the code before a change) beside this
    run's, in one table."""
    old, new = _leaves(before), _leaves(after)
    rows = []
    for key in [*old, *(k for k in new if k not in old)]:
        a, b = old.get(key), new.get(key)
        ratio = f"{a / b:.2f}x" if a and b else "—"
        rows.append([key, _show(a), _show(b), ratio])
    print("\n## Before and after (before / after: the speed-up)\n")
    print(markdown(["figure", "before", "after", "before / after"], rows))


def _leaves(figures: object, path: str = "") -> dict[str, float]:
    if isinstance(figures, dict):
        found: dict[str, float] = {}
        for key, value in figures.items():
            found |= _leaves(value, f"{path}.{key}" if path else str(key))
        return found
    if isinstance(figures, list):
        found = {}
        for row in figures:
            label = next((f"{k}={row[k]}" for k in ("seeds", "words") if k in row), "")
            found |= _leaves({k: v for k, v in row.items() if k not in ("seeds", "words")},
                             f"{path}[{label}]")  # fmt: skip
        return found
    if isinstance(figures, bool) or not isinstance(figures, int | float):
        return {}
    return {path: float(figures)}


def _show(value: float | None) -> str:
    return "—" if value is None else f"{value:.4g}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--part",
        choices=["all", "mlp", "recurrent", "command", "workers"],
        default="all",
        help="which figures to measure",
    )
    parser.add_argument("--seeds", default="1,10,100,1000", help="batch sizes to time")
    parser.add_argument("--sizes", default="14,1000,10000", help="lexicon sizes to time")
    parser.add_argument("--repeat", type=int, default=3, help="runs per short measurement")
    parser.add_argument(
        "--naive-iterations", type=int, default=30_000, help="per level, for the naive loop"
    )
    parser.add_argument("--json", type=Path, help="also write the figures here")
    parser.add_argument(
        "--compare", type=Path, help="an earlier --json, to print beside this run's figures"
    )
    args = parser.parse_args()
    torch.set_num_threads(1)
    paper, config = kb.load(), net.TrainingConfig()
    levels = len(paper.levels)
    peak = peak_flops()
    figures: dict[str, object] = {
        "torch_threads": torch.get_num_threads(),
        "load_average": os.getloadavg()[0],
        "peak_gflops": peak / 1e9,
    }
    print(
        f"load average {figures['load_average']:.1f} on {os.cpu_count()} cores; measured peak "
        f"{peak / 1e9:.1f} GFLOP/s a core (float64 multiply-add, SIMD); "
        f"{flops_per_iteration():.0f} operations a seed-iteration of the paper's network"
    )
    if args.part in ("all", "command"):
        figures["command"] = command_part(args.repeat)
    if args.part in ("all", "recurrent"):
        figures["recurrent"] = recurrent_part(args.repeat)
    if args.part in ("all", "workers"):
        figures["workers"] = workers_part(peak)
    if args.part in ("recurrent", "command", "workers"):
        _finish(args, figures)
        return

    started = time.perf_counter()
    net.train(paper, net.TrainingConfig(iterations=10), seeds=[0])
    figures["first_call_seconds"] = time.perf_counter() - started
    print(
        f"first call (compiled kernels loaded or compiled): {figures['first_call_seconds']:.2f} s"
    )

    naive_config = config.model_copy(update={"iterations": args.naive_iterations})
    naive = naive_curriculum(paper, naive_config, seed=0)
    naive_us = 1e6 * naive / (levels * args.naive_iterations)
    steps = levels * config.iterations
    figures["naive"] = {"iterations": levels * args.naive_iterations, "seconds": naive}
    print(
        f"naive torch loop: {naive:.2f} s for {levels} x {args.naive_iterations:,} iterations: "
        f"{naive_us:.0f} µs an iteration, {naive_us * steps / 1e6:.1f} s a curriculum"
    )

    rows, table = [], []
    for n in map(int, args.seeds.split(",")):
        seconds, cpu = ours_cpu(paper, config, n, args.repeat if n <= 100 else 1)
        naive_same = naive_us * 1e-6 * steps * n
        numpy_us = numpy_batched_us(n, config)
        rows.append(
            {
                "seeds": n,
                "seconds": seconds,
                "cpu_seconds": cpu,
                "naive_seconds_extrapolated": naive_same,
                "numpy_batched_us_per_iteration": numpy_us,
            }
        )
        table.append(
            [
                str(n),
                f"{seconds:.3f}",
                f"{cpu:.3f}",
                SEED_TARGETS.get(n, "—"),
                f"{1e6 * cpu / steps:.1f}",
                f"{1e6 * cpu / steps / n:.3f}",
                f"{1e6 * flops_per_iteration() / peak:.4f}",
                f"{naive_same:,.0f}",
                f"{naive_same / seconds:,.0f}x",
                f"{numpy_us:.0f} µs, {numpy_us * steps / 1e6:.1f} s",
            ]
        )
    figures["seeds"] = rows
    print("\n## Seeds: the paper's curriculum (3 x 30,000 iterations)\n")
    header = ["seeds", "seconds", "CPU s", "target: s", "µs an iteration (CPU)"]
    header += ["µs a network-iteration (CPU)", "floor: µs"]
    header += ["naive loop, same work: s", "speed-up", "numpy batched: an iteration, a curriculum"]
    print(markdown(header, table))

    rows, table = [], []
    quiet = config.model_copy(update={"record_every": config.iterations})
    tenth = quiet.model_copy(update={"iterations": config.iterations // 10})
    short = config.model_copy(update={"iterations": min(2000, args.naive_iterations)})
    for size in map(int, args.sizes.split(",")):
        base = paper if size == len(paper) else synthetic_lexicon(size)
        whole = ours(base, quiet, 1, args.repeat)
        part = ours(base, tenth, 1, args.repeat)
        # Two lengths of run separate the cost of an iteration from the cost of a level
        # (initialising, transferring targets, checking every word's grounding).
        per_iteration = (whole - part) / (levels * (quiet.iterations - tenth.iterations))
        per_level = (part - levels * tenth.iterations * per_iteration) / levels
        recorded = ours(base, config, 1, 1)
        naive_size = 1e6 * naive_curriculum(base, short, 0) / (levels * short.iterations)
        rows.append(
            {
                "words": size,
                "seconds": whole,
                "us_per_iteration": 1e6 * per_iteration,
                "seconds_per_level": per_level,
                "seconds_with_curves": recorded,
                "naive_us_per_iteration": naive_size,
            }
        )
        table.append(
            [
                f"{size:,}",
                f"{whole:.3f}",
                f"{1e6 * per_iteration:.3f}",
                f"{per_level:.4f}",
                f"{recorded:.2f}",
                f"{naive_size:.0f}",
            ]
        )
    figures["sizes"] = rows
    print("\n## Lexicon size: one seed, 3 x 30,000 iterations, 8 primitives\n")
    header = ["words", "seconds", "µs an iteration", "s a level (fixed)"]
    header += ["with RMSE curves: s", "naive loop: µs an iteration"]
    print(markdown(header, table))
    _finish(args, figures)


def _finish(args: argparse.Namespace, figures: dict[str, object]) -> None:
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(figures, indent=2) + "\n")
    if args.compare:
        compare(json.loads(args.compare.read_text()), figures)


if __name__ == "__main__":
    main()
