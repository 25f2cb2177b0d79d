"""'Did you mean …?': the closest known names to a misspelt one."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from rapidfuzz import process
from rapidfuzz.distance import OSA

_CHUNK = 256  # queries per distance matrix: 256 x 100k bytes stays small


def _budget(query: str) -> int:
    """How many edits still count as a misspelling: one per three characters, at least one."""
    return max(1, len(query) // 3)


def closest(query: str, choices: Sequence[str]) -> str | None:
    """The choice fewest edits away (case ignored, a swap counts as one), or None.

    >>> closest("GRAPS", ["PUSH", "GRASP", "STOP"])
    'GRASP'
    >>> closest("primitive", ["name", "primitives", "words"])
    'primitives'
    >>> closest("XYZZY", ["PUSH", "GRASP"]) is None
    True
    """
    return closest_many([query], choices)[0]


def closest_many(queries: Sequence[str], choices: Sequence[str]) -> list[str | None]:
    """``closest`` for many queries at once, in one vectorised pass over the choices.

    Ties go to the choice listed first, so suggestions follow declaration order.
    """
    if not choices:
        return [None] * len(queries)
    upper = [c.upper() for c in choices]
    found: list[str | None] = []
    for start in range(0, len(queries), _CHUNK):
        chunk = [q.upper() for q in queries[start : start + _CHUNK]]
        cutoff = max(_budget(q) for q in chunk)
        distances = process.cdist(
            chunk, upper, scorer=OSA.distance, score_cutoff=cutoff, dtype=np.int32, workers=-1
        )
        best = distances.argmin(axis=1)
        for row, index in enumerate(best):
            query = queries[start + row]
            near = distances[row, index] <= _budget(query) and choices[index] != query
            found.append(choices[index] if near else None)
    return found
