"""What a ball does once iCub lets go of it: GRASP then RELEASE on every ball of the catalogue
(lexicon/objects.yaml, 3.5 to 6.8 cm), each placed by N seeds (issue 15: a REJECT hands the
object back with GIVE, whose RELEASE must leave it at rest on the table).

    python benchmarks/bench_release.py                # every catalogue ball x robot seeds 0-2
    python benchmarks/bench_release.py --seeds 1 --shapes sphere,cylinder

From the first physics step at which the hand no longer holds the object (thumb and a finger on
opposing sides, measured from the contacts) to the end of RELEASE, an observer records the
object's horizontal speed (the speed that sets a ball rolling; its fall onto the table is not
counted) and the last moment it moved at ``sim.outcome.REST_SPEED`` or faster. The figures:
the RELEASEs achieved (the object free and at rest on the table, judged as RELEASE judges it,
within ``sim.outcome.REST_TIMEOUT``) beside the expectation (all of them), the peak speed after
the hand let go, and how long the object took from then to come to rest; every failure's reason.
"""

from __future__ import annotations

import argparse
import os
import time
from typing import TYPE_CHECKING

import numpy as np

from groundwork.app.decide import scene_of
from kb.objects import load_catalogue
from sim.outcome import REST_SPEED
from sim.run import Simulator

if TYPE_CHECKING:
    from sim.embodiment import Embodiment
    from sim.episode import ActionRecord
    from sim.world import World

EXPECTED = 1.0
"""Every RELEASE after a GRASP that held leaves the object at rest on the table."""


class AfterLettingGo:
    """The object's peak horizontal speed (m/s) once the hand let go, and when (s after letting
    go) it last moved at ``REST_SPEED`` or faster."""

    def __init__(self) -> None:
        self.grasped = False
        self.let_go: float | None = None
        self.peak = 0.0
        self.last_moving = 0.0

    def grasp_over(self, record: ActionRecord) -> None:
        self.grasped = self.grasped or record.name == "grasp"

    def observe(self, world: World, body: Embodiment) -> None:
        if not self.grasped or world.object is None:
            return
        if self.let_go is None:
            if body.holding():
                return
            self.let_go = world.time
        linear, _ = world.client.getBaseVelocity(world.object)
        horizontal = float(np.hypot(linear[0], linear[1]))
        self.peak = max(self.peak, horizontal)
        if float(np.linalg.norm(linear)) >= REST_SPEED:
            self.last_moving = world.time - self.let_go


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3, help="placements of each object")
    parser.add_argument("--shapes", default="sphere")
    args = parser.parse_args()
    shapes = args.shapes.split(",")
    objects = [obj for obj in load_catalogue().objects if obj.shape in shapes]
    released, peaks, rests, failures = [], [], [], []
    started = time.perf_counter()
    with Simulator("icub") as simulator:
        for obj in objects:
            for seed in range(args.seeds):
                watch = AfterLettingGo()
                episode = simulator.run(["grasp", "release"], seed=seed, scene=scene_of(obj),
                                        observers=[watch], on_action=watch.grasp_over)  # fmt: skip
                grasp, release = episode.actions
                if not grasp.achieved:
                    failures.append(f"{obj.name} seed {seed}: not held: {grasp.reason}")
                    continue
                released.append(release.achieved)
                peaks.append(watch.peak)
                rests.append(watch.last_moving)
                if not release.achieved:
                    failures.append(f"{obj.name} seed {seed}: {release.reason}"
                                    f" (peak {watch.peak:.3f} m/s after letting go)")  # fmt: skip
    load = ", ".join(f"{value:.1f}" for value in os.getloadavg())
    print(f"GRASP + RELEASE on iCub: {len(objects)} catalogue objects ({', '.join(shapes)})"
          f" x {args.seeds} placements ({time.perf_counter() - started:.0f} s,"
          f" load average {load})")  # fmt: skip
    if released:
        rate = sum(released) / len(released)
        verdict = "meets" if rate >= EXPECTED else "below"
        print(f"  RELEASE achieved {sum(released)}/{len(released)} = {rate:.0%} of those held"
              f" ({verdict} the expectation, {EXPECTED:.0%})")  # fmt: skip
        print(f"  peak horizontal speed after letting go: median {np.median(peaks):.3f} m/s,"
              f" largest {max(peaks):.3f} m/s")  # fmt: skip
        print(f"  moving (>= {REST_SPEED:g} m/s) until, after letting go: median"
              f" {np.median(rests):.2f} s, largest {max(rests):.2f} s")  # fmt: skip
    for failure in failures:
        print(f"    {failure}")


if __name__ == "__main__":
    main()
