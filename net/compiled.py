"""The architectures' compiled kernels: whether a run will find them in the cache, and filling
the cache ahead of the first run.

numba compiles a kernel at its first call and keeps the machine code in the user's cache
(``groundwork.jit``), keyed on the kernel's source file and the CPU: nothing can be compiled
at install time by pip (an editable install runs no code) nor shipped (the code is the CPU's
own). ``warm`` compiles every kernel of every architecture once, for every variant a batch may
take (the 2011 network's lane widths), so that no later run compiles; ``ready`` tells a
caller, before a run, whether it would compile, so that it can say so.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numba

from groundwork.jit import cached
from net.architecture import ARCHITECTURES, architecture
from net.config import TrainingConfig


@dataclass(frozen=True)
class Warmed:
    """What ``warm`` did for one architecture and batch size."""

    architecture: str
    networks: int
    compiled: bool
    """False when every kernel was in the cache already (loaded, not compiled)."""
    seconds: float


def cache_path() -> Path:
    """Where numba keeps the compiled kernels (``groundwork.jit``)."""
    return Path(numba.config.CACHE_DIR)


def ready(config: TrainingConfig, n_seeds: int, workers: int = 1) -> bool:
    """Whether training ``n_seeds`` seeds with ``config``'s architecture, shared among
    ``workers`` processes, finds every kernel compiled in the cache (and so starts at once)."""
    from net.curriculum import worker_shares

    model = architecture(config.model)
    sizes = {len(share) for share in worker_shares(range(n_seeds), workers)}
    return all(cached(kernel) for n in sizes for kernel in model.kernels(n))


def warm(
    names: Iterable[str] | None = None, starting: Callable[[str, int], None] | None = None
) -> list[Warmed]:
    """Compile (or load) every kernel of the architectures ``names`` (all registered ones by
    default) for every batch size in their ``batch_sizes``, by training the paper's lexicon
    for two iterations; afterwards ``ready`` is true for any batch of them. ``starting`` is
    told (architecture, batch size) before each."""
    import kb
    from net.curriculum import train

    paper = kb.load()
    done = []
    for name in ARCHITECTURES.names() if names is None else names:
        config = TrainingConfig(model=name, iterations=2, record_every=1)
        for n in architecture(name).batch_sizes:
            compiled = not ready(config, n)
            if starting is not None:
                starting(name, n)
            started = time.perf_counter()
            train(paper, config, seeds=range(n))
            done.append(Warmed(name, n, compiled, time.perf_counter() - started))
    return done
