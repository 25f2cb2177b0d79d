"""Hidden codes: where grounding transfer puts a new word among the words it was described by.

A word's **hidden code** is the hidden layer's activations for its localist input. For each
higher word, after each stage from its own on, we compare its distance to the **combination**
of its description words' codes (their mean, at the same moment) with its mean distance to
the **unrelated** words (every other word of the lexicon that is neither in its description
nor in that of any word it depends on, nor depends on it), among those learned by then. A
ratio below 1 says grounding
transfer placed the word where its description is. As a control, its mean distance to the
combinations of the *other* descriptions of its level: nearer its own than those says the
place is its description's, not just where higher words go. Over seeds, means with 95 %
intervals (Student's t) and the share of seeds whose ratio is below 1 (Wilson).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy import stats

from groundwork.files import atomic_path
from kb.knowledge import KnowledgeBase
from net.results import TrainingRun
from net.stuck import Proportion


@dataclass(frozen=True)
class Interval:
    """A mean over seeds with its 95 % confidence interval (Student's t)."""

    mean: float
    low: float
    high: float

    @classmethod
    def of(cls, values: np.ndarray) -> Interval:
        """
        >>> Interval.of(np.array([1.0, 2.0, 3.0])).mean
        2.0
        """
        mean = float(values.mean())
        if len(values) < 2:
            return cls(mean, mean, mean)
        half = float(stats.t.ppf(0.975, len(values) - 1) * stats.sem(values))
        return cls(mean, mean - half, mean + half)


@dataclass(frozen=True)
class Placement:
    """One higher word after one stage: its distances over seeds."""

    word: str
    stage: str
    to_description: Interval
    to_unrelated: Interval
    to_other_descriptions: Interval | None
    """The mean distance to the combinations of its level's other words' descriptions (None
    for a word alone in its level)."""
    ratio: Interval
    closer: Proportion
    """Seeds in which the word is nearer its description's combination than, on average, the
    unrelated words."""

    def as_dict(self) -> dict[str, object]:
        return {
            "word": self.word,
            "stage": self.stage,
            "to_description": self.to_description.__dict__,
            "to_unrelated": self.to_unrelated.__dict__,
            "to_other_descriptions": None
            if self.to_other_descriptions is None
            else self.to_other_descriptions.__dict__,
            "ratio": self.ratio.__dict__,
            "closer": self.closer.as_dict(),
        }


def unrelated(base: KnowledgeBase, word: str) -> tuple[str, ...]:
    """The words that have nothing to do with ``word``: not it, not among the words its
    meaning is built from (at any depth), not built from it.

    >>> import kb
    >>> unrelated(kb.load(), "KEEP")
    ('PUSH', 'PULL', 'RELEASE', 'SMILE', 'FROWN', 'NEUTRAL', 'GIVE', 'RECEIVE', 'REJECT')
    """
    related = {word} | _below(base, word) | set(base.dependents(word, transitive=True))
    return tuple(name for name in base.names if name not in related)


def _below(base: KnowledgeBase, word: str) -> set[str]:
    found: set[str] = set()
    todo = list(base[word].description)
    while todo:
        name = todo.pop()
        if name not in found:
            found.add(name)
            todo.extend(base[name].description)
    return found


def placements(base: KnowledgeBase, run: TrainingRun) -> tuple[Placement, ...]:
    """Every higher word's placement after every stage from its own on."""
    index = {name: i for i, name in enumerate(run.words)}
    found = []
    for level in run.levels[1:]:
        described = {
            word: [index[name] for name in base[word].description] for word in level.level.words
        }
        for word in level.level.words:
            for later in run.levels[level.level.index :]:
                learned = {w for lv in run.levels[: later.level.index + 1] for w in lv.level.words}
                others = [index[name] for name in unrelated(base, word) if name in learned]
                codes = later.hidden  # (seeds, words, hidden)
                own = codes[:, index[word]]
                combos = {w: codes[:, units].mean(axis=1) for w, units in described.items()}
                near = np.linalg.norm(own - combos[word], axis=1)
                far = np.linalg.norm(own[:, None] - codes[:, others], axis=2).mean(axis=1)
                rivals = [np.linalg.norm(own - c, axis=1) for w, c in combos.items() if w != word]
                ratio = near / far
                found.append(
                    Placement(
                        word=word,
                        stage=later.name,
                        to_description=Interval.of(near),
                        to_unrelated=Interval.of(far),
                        to_other_descriptions=Interval.of(np.mean(rivals, axis=0))
                        if rivals
                        else None,
                        ratio=Interval.of(ratio),
                        closer=Proportion(int((ratio < 1).sum()), len(ratio)),
                    )
                )
    return tuple(found)


def principal_components(codes: np.ndarray, k: int = 2) -> np.ndarray:
    """``codes`` (points, hidden) projected on their first ``k`` principal components.

    >>> pcs = principal_components(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]))
    >>> np.allclose(np.abs(pcs[:, 0]), [2**0.5, 0.0, 2**0.5]), np.allclose(pcs[:, 1], 0)
    (True, True)
    """
    centred = codes - codes.mean(axis=0)
    _, _, axes = np.linalg.svd(centred, full_matrices=False)
    return centred @ axes[:k].T


def pca_figure(base: KnowledgeBase, run: TrainingRun, seed: int, path: Path) -> Path:
    """One panel per stage: every word's hidden code after that stage, for ``seed``, on the
    first two principal components of that stage's codes; each higher word already learned
    is joined to the combination (x) of its description words' codes. Written atomically."""
    k = run.position(seed)
    levels = {name: level.level.index for level in run.levels for name in level.level.words}
    figure = Figure(figsize=(4.2 * len(run.levels), 4.2), layout="constrained")
    for panel, stage in enumerate(run.levels):
        axes = figure.add_subplot(1, len(run.levels), panel + 1)
        codes = stage.hidden[k]
        combos = {
            word: codes[[run.words.index(n) for n in base[word].description]].mean(axis=0)
            for word in run.words
            if 0 < levels[word] <= stage.level.index
        }
        points = principal_components(np.vstack([codes, *combos.values()]))
        where = dict(zip(run.words, points[: len(run.words)], strict=True))
        for i, (word, _) in enumerate(combos.items()):
            x, y = points[len(run.words) + i]
            axes.plot([x, where[word][0]], [y, where[word][1]], color="grey", linewidth=0.6)
            axes.plot(x, y, "x", color=f"C{levels[word]}", markersize=5)
        for word, (x, y) in where.items():
            learned = levels[word] <= stage.level.index
            axes.plot(x, y, "o", color=f"C{levels[word]}", alpha=1.0 if learned else 0.25)
            axes.annotate(word, (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        for level in run.levels:
            axes.plot([], [], "o", color=f"C{level.level.index}", label=level.name)
        axes.legend(loc="best", fontsize="x-small")
        axes.set_title(f"after {stage.name}")
        axes.set_xlabel("PC 1")
        axes.set_ylabel("PC 2")
        axes.grid(True, alpha=0.2)
    figure.suptitle(
        f"Hidden codes, seed {run.seeds[k]}: x marks the mean of a word's description words' "
        "codes (faded: not yet learned)",
        fontsize="small",
    )
    FigureCanvasAgg(figure)
    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=120)
    return path
