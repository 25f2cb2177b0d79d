"""How well and how fast iCub's fingers grasp: success over many episodes, and speed.

    python benchmarks/bench_grasp.py                      # 14 words x 100 seeds on iCub
    python benchmarks/bench_grasp.py --seeds 10 --words GIVE,PICK
    python benchmarks/bench_grasp.py --first 30 --seeds 30   # seeds 30-59
    python benchmarks/bench_grasp.py --robot panda --seeds 5
    python benchmarks/bench_grasp.py --adversarial 20     # frictionless and 100 kg cubes only

For every word of the paper's lexicon and every seed (the default scene, the object placed by
the seed): the share of GRASP actions achieved (target: at least 95 %), the share of whole
words achieved, the failure reasons counted; the real-time factor of the episodes on one core
(simulated time over the CPU time of this process, planning included; target: at least 3x),
the same over wall time (which a loaded machine inflates; on a quiet one they agree), and the
physics-only factor (simulated time over the CPU time spent in PyBullet's step). Then GRASP
on a frictionless cube and on a 100 kg cube, which must never be achieved (target: 0 %).
"""

from __future__ import annotations

import argparse
import os
import time
from collections import Counter

import kb
from sim.robots import ROBOTS
from sim.run import Simulator
from sim.scene import Scene, SceneObject


class Timed:
    """A simulator whose world adds up the CPU time of its physics steps (PyBullet DIRECT
    runs in this process, on this thread)."""

    def __init__(self, robot: str) -> None:
        self.simulator = Simulator(robot)
        self.physics = 0.0
        step = self.simulator.world.step

        def timed_step() -> None:
            started = time.process_time()
            step()
            self.physics += time.process_time() - started

        self.simulator.world.step = timed_step  # type: ignore[method-assign]

    def run(self, plan: list[str], seed: int, scene: Scene) -> tuple[list, float, float, float]:
        """The action records of ``plan``, the episode's CPU, wall and simulated seconds."""
        cpu, wall = time.process_time(), time.perf_counter()
        episode = self.simulator.run(plan, seed, scene=scene)
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
        return list(episode.actions), cpu, wall, episode.duration


def _rate(hits: int, total: int) -> str:
    return f"{100 * hits / total:5.1f} % ({hits}/{total})" if total else "  n/a"


def words(robot: str, seeds: int, names: list[str] | None, first: int = 0) -> None:
    base = kb.load()
    timed = Timed(robot)
    grasps = achieved = episodes = 0
    grasped = 0
    reasons: Counter[str] = Counter()
    cpu = wall = simulated = 0.0
    for word in names or base.names:
        plan = [base[p].motor for p in base.expand(word).sequence]
        for seed in range(first, first + seeds):
            records, cpu_time, wall_time, sim_time = timed.run(plan, seed, Scene())
            cpu += cpu_time
            wall += wall_time
            simulated += sim_time
            episodes += 1
            achieved += all(r.achieved for r in records)
            for record in records:
                if record.name == "grasp":
                    grasps += 1
                    grasped += record.achieved
                if not record.achieved:
                    reasons[f"{record.name}: {record.reason[:90]}"] += 1
        print(f"  {word}: done ({seeds} seeds)", flush=True)
    print(f"{robot}, seeds {first}-{first + seeds - 1} per word, {episodes} episodes")
    print(f"  GRASP achieved       {_rate(grasped, grasps)}   target >= 95 %")
    print(f"  whole word achieved  {_rate(achieved, episodes)}")
    print(f"  real-time factor     {simulated / cpu:5.2f}x   target >= 3x (one core, CPU time)")
    print(
        f"    over wall time     {simulated / wall:5.2f}x   (load average {os.getloadavg()[0]:.1f})"
    )
    print(
        f"  physics-only factor  {simulated / timed.physics:5.2f}x   (CPU time in PyBullet's step)"
    )
    for reason, count in reasons.most_common(10):
        print(f"    {count:4d}  {reason}")


def adversarial(robot: str, seeds: int) -> None:
    timed = Timed(robot)
    for label, spec in (
        ("frictionless cube", SceneObject(friction=0.0)),
        ("100 kg cube", SceneObject(mass=100.0)),
    ):
        hits = 0
        examples: Counter[str] = Counter()
        for seed in range(seeds):
            records, *_ = timed.run(["grasp"], seed, Scene(object=spec))
            hits += records[0].achieved
            examples[records[0].reason[:90]] += 1
        print(f"  GRASP of a {label:18s} achieved {_rate(hits, seeds)}   target 0 %")
        for reason, count in examples.most_common(3):
            print(f"    {count:4d}  {reason}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", choices=ROBOTS.names(), default="icub")
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--first", type=int, default=0, help="the first seed (default 0)")
    parser.add_argument("--words", help="comma-separated words (default: all 14)")
    parser.add_argument(
        "--adversarial", type=int, default=20, help="seeds for the frictionless and heavy cubes"
    )
    args = parser.parse_args()
    if args.seeds:
        words(args.robot, args.seeds, args.words.split(",") if args.words else None, args.first)
    if args.adversarial:
        adversarial(args.robot, args.adversarial)


if __name__ == "__main__":
    main()
