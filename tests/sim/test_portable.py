"""The same seed gives the same episode on any CPU: with numpy's AVX-512 versions of its
functions and OpenBLAS's kernels for this CPU, or with them turned off, every step of an
episode is the same to the last bit (:mod:`sim.exact` says why it could differ)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from sim.assets import cache_dir

NO_AVX512 = {
    "NPY_DISABLE_CPU_FEATURES": (
        "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL AVX512_SPR X86_V4"
    ),
    "OPENBLAS_CORETYPE": "Prescott",  # OpenBLAS's plain SSE3 kernels
}

EPISODE = """
import hashlib, json
from sim.run import Simulator

class Steps:
    def __init__(self):
        self.digest = hashlib.sha256()
        self.last = None
    def observe(self, world, body):
        client = world.client
        joints = [s[:2] for s in client.getJointStates(body.body, body.movable.tolist())]
        pose = client.getBasePositionAndOrientation(world.object)
        self.last = [[float(v) for v in state] for state in joints], [list(p) for p in pose]
        self.digest.update(repr((world.time, self.last, body.targets.tolist())).encode())

with Simulator("icub") as simulator:
    steps = Steps()
    episode = simulator.run(["grasp", "pull", "stop"], seed=1, observers=[steps])
print(json.dumps({"actions": [a.as_json() for a in episode.actions],
                  "steps": steps.digest.hexdigest(), "last": [repr(steps.last)]}))
"""


def _episode(tmp_path, name: str, extra: dict[str, str]) -> dict[str, object]:
    # Each run settles the robot itself (its own cache of settled states) and shares the
    # prepared robot description.
    cache = tmp_path / name
    cache.mkdir()
    (cache_dir() / "icub").mkdir(parents=True, exist_ok=True)
    (cache / "icub").symlink_to(cache_dir() / "icub", target_is_directory=True)
    env = {key: value for key, value in os.environ.items() if key not in NO_AVX512}
    env |= {"GROUNDWORK_CACHE": str(cache), **extra}
    run = subprocess.run([sys.executable, "-c", EPISODE], env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout.splitlines()[-1])


@pytest.mark.slow
def test_an_episode_is_the_same_to_the_last_bit_without_avx512_and_cpu_specific_blas(tmp_path):
    here = _episode(tmp_path, "here", {})
    plain = _episode(tmp_path, "plain", NO_AVX512)
    assert here["actions"] == plain["actions"]
    assert here["last"] == plain["last"]
    assert here["steps"] == plain["steps"]
