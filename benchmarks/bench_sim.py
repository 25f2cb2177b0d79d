"""How fast the robot runs: real-time factor during an episode and wall time per word.

    python benchmarks/bench_sim.py                 # iCub, the paper's 14 words
    python benchmarks/bench_sim.py --robot panda
    python benchmarks/bench_sim.py --self-collision --words ACCEPT

For each word: the wall time of the whole ``kb run WORD`` command (a fresh process: imports,
loading the robot, the episode), and, in process, the setup time (world, robot, kinematic
twin) and the episode's simulated time over its wall time (the real-time factor, 240 Hz
physics in PyBullet DIRECT mode, planning included).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

import numpy as np

import kb
from sim.queue import ActionQueue
from sim.robots import ROBOTS
from sim.run import embodiment
from sim.scene import Scene
from sim.world import World


def episode_timing(plan: list[str], robot: str, seed: int, self_collision: bool):
    """(setup seconds, episode wall seconds, simulated seconds, all achieved)."""
    started = time.perf_counter()
    scene = Scene()
    assert scene.object is not None
    world = World(scene, scene.object.place(np.random.default_rng(seed)))
    body = embodiment(robot, world, self_collision)
    queue = ActionQueue(world, body)
    for name in plan:
        queue.push_action(name)
    ready = time.perf_counter()
    records = queue.run()
    done = time.perf_counter()
    body.close()
    world.close()
    return ready - started, done - ready, world.time, all(r.achieved for r in records)


def command_time(word: str, robot: str) -> float:
    """Wall seconds of ``kb run WORD`` in a fresh process."""
    started = time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", "from kb.cli import main; main()", "run", word, "--robot", robot],
        check=False,
        capture_output=True,
    )
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", choices=ROBOTS.names(), default="icub")
    parser.add_argument("--words", help="comma-separated words (default: all)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--self-collision", action="store_true")
    args = parser.parse_args()
    base = kb.load()
    words = args.words.split(",") if args.words else list(base.names)
    print(f"robot {args.robot}, seed {args.seed}, self-collision {args.self_collision}")
    print(f"{'word':<8} {'kb run':>8} {'setup':>7} {'episode':>8} {'sim':>6} {'x real':>7}  ok")
    total_sim = total_wall = 0.0
    for word in words:
        plan = [base[p].motor for p in base.expand(word).sequence]
        setup, wall, simulated, ok = episode_timing(
            plan, args.robot, args.seed, args.self_collision
        )
        command = command_time(word, args.robot)
        total_sim += simulated
        total_wall += wall
        factor = simulated / wall if wall > 0 else float("inf")
        print(
            f"{word:<8} {command:7.2f}s {setup:6.2f}s {wall:7.2f}s {simulated:5.2f}s"
            f" {factor:6.1f}x  {'yes' if ok else 'NO'}"
        )
    print(
        f"all episodes: {total_sim:.1f} s simulated in {total_wall:.1f} s"
        f" = {total_sim / total_wall:.1f}x real time"
    )


if __name__ == "__main__":
    main()
