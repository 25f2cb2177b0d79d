"""numba, set up once for every compiled kernel of groundwork.

Import this module before decorating a kernel and decorate with ``JIT``:

- the compiled kernels are cached in the user's cache (``groundwork.cache``, under
  ``numba/``), never in the source tree, unless ``NUMBA_CACHE_DIR`` says otherwise;
- numba's array support is loaded without importing ``scipy.linalg``. Loading it (at the first
  call of any kernel, cached or not) imports ``scipy.linalg`` only to learn whether ``np.dot``
  of two vectors may call BLAS: 0.2-0.6 s, a fifth of ``kb train --seeds 1``. With
  ``scipy.linalg`` hidden for that one import, numba takes its own loop for that product
  (kernels here call no BLAS) and ``scipy.linalg`` imports as usual afterwards, for numba's
  ``np.linalg`` functions too. Nothing is hidden if ``scipy.linalg`` is already imported;
- straight-line code is vectorised too (numba's ``SLP_VECTORIZE``, which numba leaves off
  unless ``NUMBA_SLP_VECTORIZE`` says otherwise): a loop over a constant number of SIMD lanes
  (``net.kernel``) is unrolled before the loop vectoriser sees it, and only this pass then
  puts it in SIMD registers. It does the same IEEE operations in the same order (no
  reassociation without fast-math), so no result changes;
- a kernel may declare its array arguments unaliased (``NOALIAS``);
- ``cached`` tells whether a kernel's compiled code is in the cache for this machine, so a
  caller can say that a first run compiles before it does.
"""

from __future__ import annotations

import os
import sys

import numba
from numba.core.cpu import CPUTargetOptions
from numba.core.dispatcher import Dispatcher
from numba.core.options import TargetOptions

from groundwork.cache import cache_dir

JIT = {"cache": True, "error_model": "numpy", "nogil": True}
"""The options of every kernel: cached, numpy's floating-point semantics, the GIL released."""

NOALIAS = {"noalias": True}
"""The option of a kernel whose array arguments never share memory that it writes: the
compiler may then keep values in registers and do adjacent elements in one SIMD operation
(numba has the flag, which its parallel loops set, but not the decorator option; it is added
below)."""

if not hasattr(CPUTargetOptions, "noalias"):
    CPUTargetOptions.noalias = TargetOptions.Mapping("noalias")
if "NUMBA_SLP_VECTORIZE" not in os.environ:  # read when numba first compiles, not before
    numba.config.SLP_VECTORIZE = 1

if not numba.config.CACHE_DIR:
    numba.config.CACHE_DIR = str(cache_dir() / "numba")


def cached(kernel: Dispatcher) -> bool:
    """Whether numba's cache holds ``kernel`` (some signature of it) compiled from its current
    source for this CPU and numba, so that its first call loads rather than compiles.

    It reads numba's index of the kernel the way numba does before compiling (numba has no
    public call for it); if numba's cache changes shape, the answer is "not cached"."""
    try:
        cache = kernel._cache
        index = cache._cache_file._load_index()
        wanted = cache._index_key(None, kernel.targetctx.codegen())[1:]
    except Exception:  # numba's internals moved: assume the worst
        return False
    return any(key[1:] == wanted for key in index)


def _load_array_support() -> None:
    if "scipy.linalg" in sys.modules or "numba.np.arraymath" in sys.modules:
        return
    hidden = "scipy.linalg" if "scipy" in sys.modules else "scipy"
    sys.modules[hidden] = None  # type: ignore[assignment]  # importing it fails at once
    try:
        import numba.np.arraymath  # noqa: F401  (what asks for scipy.linalg)
    finally:
        del sys.modules[hidden]


_load_array_support()
