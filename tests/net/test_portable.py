"""The same seeds train the same networks on any x86-64 CPU: every weight of the 2011 network,
the recurrent one and the dictionary one is the same to the last bit whether the compiled
kernels are built for this CPU or for a plain x86-64 one, with or without numpy's AVX-512
functions, OpenBLAS's kernels for this CPU, libm's fused multiply-add versions, and torch's
kernels for this CPU or for AVX2 (docs/network.md, "On other CPUs")."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import pytest
from safetensors.numpy import load_file

ELSEWHERE = {
    "NUMBA_CPU_NAME": "generic",  # the kernels compiled for x86-64 itself: SSE2, no FMA
    "NPY_DISABLE_CPU_FEATURES": (
        "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL AVX512_SPR X86_V4"
    ),
    "OPENBLAS_CORETYPE": "Prescott",  # OpenBLAS's plain SSE3 kernels
    "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX512F,-AVX2,-FMA",  # libm's versions without FMA
    "ATEN_CPU_CAPABILITY": "avx2",  # what torch picks on a CPU with AVX2 and no AVX-512
}
"""Another CPU, as far as one process can pretend: what every library picks on it."""

MODELS = ("mlp", "recurrent", "dictionary")
KB = [sys.executable, "-c", "from groundwork.cli import main; main()"]


def _weights(where: Path, model: str, extra: dict[str, str]) -> dict[str, str]:
    """A digest of every array of every seed's checkpoint of ``model`` trained under
    ``extra``, by file."""
    out = where / model
    env = {key: value for key, value in os.environ.items() if key not in ELSEWHERE}
    env |= extra
    seeds = [] if model == "dictionary" else ["--seeds", "4"]  # one network, trained in torch
    command = [*KB, "train", "--model", model, *seeds, "--out", str(out), "-q"]
    run = subprocess.run(command, env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    digests = {}
    for checkpoint in sorted(out.glob("seed-*.safetensors")):
        arrays = load_file(checkpoint)
        digest = hashlib.sha256()
        for name in sorted(arrays):
            digest.update(name.encode() + arrays[name].tobytes())
        digests[checkpoint.name] = digest.hexdigest()
    assert digests, f"no checkpoint in {out}"
    return digests


@pytest.mark.slow
@pytest.mark.parametrize("model", MODELS)
def test_a_network_is_the_same_to_the_last_bit_on_a_plain_x86_64_cpu(tmp_path, model):
    here = _weights(tmp_path / "here", model, {})
    cache = tmp_path / "numba"  # compiled for the plain CPU, not loaded from this one's cache
    elsewhere = _weights(
        tmp_path / "elsewhere", model, {**ELSEWHERE, "NUMBA_CACHE_DIR": str(cache)}
    )
    assert here == elsewhere
