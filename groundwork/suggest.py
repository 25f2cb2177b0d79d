"""'Did you mean …?': the closest known names to a misspelt one.

rapidfuzz is imported on the first suggestion, not before: a clean lexicon never needs one.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

_CHUNK = 256  # queries per distance matrix: 256 x 100k distances stays small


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
    """``closest`` for many queries at once; ties go to the choice listed first, so suggestions
    follow declaration order.

    Where numpy is installed (any extra brings it) the queries are scored in one vectorised,
    multi-threaded distance matrix; in the core install, one search per query over only the
    choices whose length is within its budget (each edit changes the length by one at most).
    Both give the same answers.

    >>> closest_many(["GRAPS", "STPO", "QQQQQQ"], ["PUSH", "GRASP", "STOP", "STEP"])
    ['GRASP', 'STOP', None]
    """
    if not queries or not choices:  # nothing imported for nothing to suggest
        return [None] * len(queries)
    try:
        import numpy  # noqa: F401
    except ImportError:
        best = _by_length(queries, choices)
    else:
        best = _by_matrix(queries, choices)
    return [
        choices[index] if index is not None and choices[index] != query else None
        for query, index in zip(queries, best, strict=True)
    ]


def _by_matrix(queries: Sequence[str], choices: Sequence[str]) -> list[int | None]:
    import numpy as np
    from rapidfuzz import process
    from rapidfuzz.distance import OSA

    upper = [c.upper() for c in choices]
    found: list[int | None] = []
    for start in range(0, len(queries), _CHUNK):
        chunk = queries[start : start + _CHUNK]
        cutoff = max(_budget(q) for q in chunk)
        distances = process.cdist(
            [q.upper() for q in chunk], upper, scorer=OSA.distance, score_cutoff=cutoff,
            dtype=np.int32, workers=-1,
        )  # fmt: skip
        for row, index in enumerate(distances.argmin(axis=1)):
            found.append(int(index) if distances[row, index] <= _budget(chunk[row]) else None)
    return found


def _by_length(queries: Sequence[str], choices: Sequence[str]) -> list[int | None]:
    from rapidfuzz import process
    from rapidfuzz.distance import OSA

    by_length: dict[int, tuple[list[str], list[int]]] = defaultdict(lambda: ([], []))
    for index, choice in enumerate(choices):
        upper, indices = by_length[len(choice)]
        upper.append(choice.upper())
        indices.append(index)
    found: list[int | None] = []
    for query in queries:
        budget = _budget(query)
        best: tuple[int, int] | None = None  # (edits, index of the choice)
        for length in range(len(query) - budget, len(query) + budget + 1):
            if length in by_length:
                upper, indices = by_length[length]
                hit = process.extractOne(
                    query.upper(), upper, scorer=OSA.distance, score_cutoff=budget
                )
                if hit is not None and (best is None or (hit[1], indices[hit[2]]) < best):
                    best = (hit[1], indices[hit[2]])
        found.append(None if best is None else best[1])
    return found
