"""The order in which a level's patterns are presented, one pattern per iteration."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from net.config import Presentation


class Sweeps:
    """Which pattern each network presents at each step of one level.

    ``cyclic``: the patterns in declaration order, over and over, the same for every network.
    ``shuffled``: sweep after sweep, each a new random order of all the patterns, drawn from
    each network's own generator; the order does not depend on how many steps are taken at a
    time, nor on the other networks of the batch.

    >>> rngs = [np.random.default_rng(0)]
    >>> Sweeps("cyclic", rngs, 3).take(5).tolist()
    [[0, 1, 2, 0, 1]]
    >>> sweeps = Sweeps("shuffled", rngs, 3)
    >>> first = sweeps.take(6)[0]
    >>> sorted(first[:3].tolist()), sorted(first[3:].tolist())
    ([0, 1, 2], [0, 1, 2])
    """

    def __init__(
        self, kind: Presentation, rngs: Sequence[np.random.Generator], n_patterns: int
    ) -> None:
        self.kind = kind
        self._rngs = rngs
        self._patterns = np.arange(n_patterns, dtype=np.int64)
        self._taken = 0
        self._pending = [self._patterns[:0]] * len(rngs)

    def take(self, count: int) -> np.ndarray:
        """The next ``count`` patterns of every network, shape (networks, count)."""
        n_patterns = len(self._patterns)
        order = np.empty((len(self._rngs), count), dtype=np.int64)
        if self.kind == "cyclic":
            order[:] = (self._taken + np.arange(count)) % n_patterns
        else:
            for n, rng in enumerate(self._rngs):
                pending = self._pending[n]
                used = min(len(pending), count)
                sweeps = -(-(count - used) // n_patterns)
                fresh = np.empty((sweeps, n_patterns), dtype=np.int64)
                fresh[:] = self._patterns
                fresh = rng.permuted(fresh, axis=1, out=fresh).ravel()
                order[n, :used] = pending[:used]
                order[n, used:] = fresh[: count - used]
                self._pending[n] = np.concatenate((pending[used:], fresh[count - used :]))
        self._taken += count
        return order
