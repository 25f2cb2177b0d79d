"""Training the dictionary network (``net.dictionary``) level by level, by grounding transfer,
beside a control trained directly on the symbolic targets, and judging both after every level.

At each level the transfer network forwards its words' description words (learning off) and
combines their outputs into the words' targets (``config.combine``); the control network,
the same architecture from the same seed, is given each word's symbolic primitive set as its
target instead. Both then train on their targets (``Learner.train_level``). The symbolic sets
only judge the transfer network (``net.scale_measures``): after its level, each word's
learned output set against its symbolic one (precision, recall, F1, exact), discriminability,
and the same of the targets transfer made; and after every few levels
(``config.forgetting_every``) and after the last, a sample of every level so far again, to see
what later levels undid (the forgetting curve). The loop over the levels is the one every
architecture runs through (``net.curriculum.through_levels``); ``DictionaryLevels`` is what
this architecture supplies to it.

The state after a complete level can be kept (``Progress``) and a run resumed from it; the
run is then the one it would have been without the stop, bit for bit (the random streams are
kept with it).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from itertools import pairwise
from typing import Any

import numpy as np
import torch

from kb.knowledge import KnowledgeBase
from net.config import TrainingConfig
from net.curriculum import Told, through_levels
from net.scale_measures import Fidelity, discriminability, symbolic_sets, unpacked
from net.transfer import transfer_targets

PROBE = 256
"""Words of a level sampled for discriminability and for the forgetting curve."""
POOL = 1000
"""Other words' symbolic sets a word's own is ranked among (sampled from the words learned)."""
THREADS = 1
"""torch's threads while training: on a small level a second thread costs more in waking it
than it saves (7.6 ms an update with 1, 44 ms with 2, on the loaded 2-core machine), and a
run on one thread is the same on any machine with as many cores or more."""
CHUNK = 2048
"""Words forwarded at once (the outputs of a chunk are CHUNK x primitives floats)."""


@dataclass(frozen=True)
class Tables:
    """The lexicon as arrays: each level's word units, and every word's symbolic primitive set
    (packed bits, judging only)."""

    levels: tuple[np.ndarray, ...]
    sets: np.ndarray
    n_primitives: int
    primitive_of: np.ndarray
    """(words,): the output unit of each primitive, -1 for a defined word."""

    @classmethod
    def of(cls, base: KnowledgeBase) -> Tables:
        levels = [
            np.array([base.index(name) for name in level.words], dtype=np.int64)
            for level in base.levels
        ]
        primitive_of = np.full(len(base.names), -1, dtype=np.int64)
        for i, word in enumerate(base.primitives):
            primitive_of[base.index(word.name)] = i
        return cls(
            tuple(levels),
            symbolic_sets(base),
            len(base.primitives),
            primitive_of,
        )

    def first(self, levels: int) -> Tables:
        """The tables of the curriculum's first ``levels`` levels (all if 0)."""
        if not levels or levels >= len(self.levels):
            return self
        return Tables(
            self.levels[:levels],
            self.sets,
            self.n_primitives,
            self.primitive_of,
        )

    def expected(self, units: np.ndarray) -> np.ndarray:
        """(units, primitives) booleans: the symbolic sets of ``units``."""
        return unpacked(self.sets[units], self.n_primitives)


class Learner:
    """One dictionary network in training: its weights (float32), its random streams (torch's
    for the weights, the order and the replay draws; numpy's for the reservoir and the
    samples judged) and its replay memory."""

    def __init__(self, n_words: int, n_outputs: int, config: TrainingConfig, seed: int) -> None:
        self.config = config
        self.generator = torch.Generator().manual_seed(seed)
        self.rng = np.random.default_rng(np.random.SeedSequence(seed))
        h, r = config.hidden, config.init_range

        def uniform(*shape: int) -> torch.Tensor:
            return (torch.rand(*shape, generator=self.generator) * 2 - 1) * r

        self.tensors: dict[str, torch.Tensor] = {
            "embedding.weight": uniform(n_words, h),
            "hidden_bias": uniform(h),
            "output.weight": uniform(n_outputs, h),
            "output.bias": uniform(n_outputs),
        }
        if not config.bias:
            self.tensors["hidden_bias"].zero_()
            self.tensors["output.bias"].zero_()
        self.replay_units = np.zeros(0, dtype=np.int64)
        self.replay_targets = torch.zeros((0, n_outputs), dtype=torch.float16)
        self.seen = 0
        """Patterns offered to the replay memory so far."""

    @torch.no_grad()
    def outputs(self, units: np.ndarray) -> torch.Tensor:
        """The outputs for ``units``, learning off, shape (units, primitives), float32."""
        t, slope = self.tensors, self.config.slope
        parts = []
        for start in range(0, len(units), CHUNK):
            rows = t["embedding.weight"][torch.from_numpy(units[start : start + CHUNK])]
            hidden = torch.sigmoid(slope * (rows + t["hidden_bias"]))
            parts.append(torch.sigmoid(slope * (hidden @ t["output.weight"].T + t["output.bias"])))
        return torch.cat(parts) if parts else torch.zeros((0, len(t["output.bias"])))

    def train_level(self, units: np.ndarray, targets: torch.Tensor, passes: int) -> None:
        """Train the level's words on ``targets`` for ``passes`` passes of minibatches of
        ``batch_size`` of them (Adam from rest), each joined by as many replayed earlier
        patterns when ``rehearse``; then offer the level's patterns to the replay memory."""
        cfg, g = self.config, self.generator
        n = len(units)
        per_batch = min(cfg.batch_size, n)
        steps = -(-passes * n // per_batch)
        replayed = min(len(self.replay_units), steps * per_batch) if cfg.rehearse else 0
        chosen = np.sort(self.rng.choice(len(self.replay_units), replayed, replace=False))
        trained_units = np.concatenate([units, self.replay_units[chosen]])
        trained_targets = torch.cat([targets, self.replay_targets[chosen].float()])
        t = self.tensors
        rows = t["embedding.weight"][torch.from_numpy(trained_units)].clone()
        learned = [rows, t["output.weight"], t["output.bias"]]
        if cfg.bias:
            learned.append(t["hidden_bias"])
        optimiser = torch.optim.Adam(learned, lr=cfg.learning_rate, betas=(cfg.momentum, 0.999))
        order = torch.randperm(n, generator=g)
        at = 0
        for _ in range(steps):
            if at + per_batch > n:
                order, at = torch.randperm(n, generator=g), 0
            batch = order[at : at + per_batch]
            at += per_batch
            if replayed:
                batch = torch.cat([batch, n + torch.randint(replayed, (per_batch,), generator=g)])
            grads = self._gradients(rows, batch, trained_targets)
            for tensor, grad in zip(learned, grads[: len(learned)], strict=True):
                tensor.grad = grad
            optimiser.step()
        t["embedding.weight"][torch.from_numpy(trained_units)] = rows
        for tensor in learned:
            tensor.grad = None
        if cfg.rehearse:
            self._remember(units, targets)

    def _gradients(
        self, rows: torch.Tensor, batch: torch.Tensor, targets: torch.Tensor
    ) -> list[torch.Tensor]:
        """The gradients of the minibatch's loss (the binary cross-entropy of its outputs,
        summed over the outputs, averaged over the patterns) for the rows, the output weights
        and bias, and the hidden bias: backpropagation written out, each step the operation
        torch's autograd would do (its ``*_backward`` functions, in its layouts), so the
        numbers are autograd's, without the loss itself (which only autograd needs)."""
        t, slope = self.tensors, self.config.slope
        hidden = torch.sigmoid(slope * (rows[batch] + t["hidden_bias"]))
        logits = slope * (hidden @ t["output.weight"].T + t["output.bias"])
        mean = torch.ones(()) / len(batch)
        # torch's binary_cross_entropy_with_logits_backward: (sigmoid(x) - target) * grad
        delta = slope * ((logits.sigmoid() - targets[batch]) * mean)
        output_weight = delta.t().mm(hidden)
        delta_hidden = slope * torch.ops.aten.sigmoid_backward(delta.mm(t["output.weight"]), hidden)
        grad_rows = torch.zeros_like(rows).index_put_((batch,), delta_hidden, accumulate=True)
        return [grad_rows, output_weight, delta.sum(0), delta_hidden.sum(0)]

    def _remember(self, units: np.ndarray, targets: torch.Tensor) -> None:
        """Reservoir sampling (algorithm R): the memory holds a uniform sample of at most
        ``replay`` of every pattern offered so far."""
        capacity = self.config.replay
        slots = np.full(len(units), -1, dtype=np.int64)
        free = max(0, min(capacity - len(self.replay_units), len(units)))
        slots[:free] = len(self.replay_units) + np.arange(free)
        for i in range(free, len(units)):
            j = int(self.rng.integers(0, self.seen + i + 1))
            if j < capacity:
                slots[i] = j
        self.seen += len(units)
        grow = len(self.replay_units) + free
        if grow > len(self.replay_units):
            extra = grow - len(self.replay_units)
            self.replay_units = np.concatenate([self.replay_units, np.zeros(extra, np.int64)])
            self.replay_targets = torch.cat(
                [self.replay_targets, torch.zeros((extra, targets.shape[1]), dtype=torch.float16)]
            )
        kept = slots >= 0
        self.replay_units[slots[kept]] = units[kept]
        self.replay_targets[torch.from_numpy(slots[kept])] = targets[torch.from_numpy(kept)].half()

    def state(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Everything the learner's future depends on: arrays, and JSON data (the streams)."""
        arrays = {name: tensor.numpy() for name, tensor in self.tensors.items()}
        arrays["replay_units"] = self.replay_units
        arrays["replay_targets"] = self.replay_targets.numpy()
        arrays["torch_generator"] = self.generator.get_state().numpy()
        return arrays, {"rng": self.rng.bit_generator.state, "seen": self.seen}

    def restore(self, arrays: dict[str, np.ndarray], data: dict[str, Any]) -> None:
        """Put back a ``state``."""
        for name in self.tensors:
            self.tensors[name] = torch.from_numpy(arrays[name].copy())
        self.replay_units = arrays["replay_units"].copy()
        self.replay_targets = torch.from_numpy(arrays["replay_targets"].copy())
        self.generator.set_state(torch.from_numpy(arrays["torch_generator"].copy()))
        self.rng.bit_generator.state = data["rng"]
        self.seen = int(data["seen"])


FORGETTING_POINTS = 10
"""Measurements of the forgetting curve over a run when ``config.forgetting_every`` is 0."""


@dataclass
class Judged:
    """What one network showed, level by level: the reported figures, each level's sampled
    words, and the forgetting curve: after every few levels, each earlier level's sampled
    words judged again (F1 and exact)."""

    levels: list[dict[str, Any]] = field(default_factory=list)
    samples: list[np.ndarray] = field(default_factory=list)
    curve: list[dict[str, Any]] = field(default_factory=list)


def judge_level(
    learner: Learner, tables: Tables, index: int, learned: np.ndarray, judged: Judged
) -> dict[str, Any]:
    """The figures of level ``index`` just after it trained: fidelity of every word's output
    set (means), discriminability of a sample of ``PROBE`` words among ``POOL`` words learned
    so far (``learned``)."""
    units = tables.levels[index]
    outputs = learner.outputs(units).numpy()
    expected = tables.expected(units)
    fidelity = Fidelity.of(outputs > learner.config.threshold, expected)
    probe = np.sort(learner.rng.choice(len(units), min(PROBE, len(units)), replace=False))
    pool = learned[
        np.sort(learner.rng.choice(len(learned), min(POOL, len(learned)), replace=False))
    ]
    ranks = discriminability(
        outputs[probe], expected[probe], tables.expected(pool), units[probe][:, None] == pool[None]
    )
    judged.samples.append(units[probe])
    return {
        **fidelity.means(),
        "discriminability": float(ranks.mean()),
        "sampled": {
            "f1": float(fidelity.f1[probe].mean()),
            "exact": float(fidelity.exact[probe].mean()),
        },
    }


def forgetting_every(config: TrainingConfig, levels: int) -> int:
    """Levels between two points of the forgetting curve: ``config.forgetting_every``, or
    enough for about ``FORGETTING_POINTS`` over ``levels``.

    >>> forgetting_every(TrainingConfig(model="dictionary"), 531)
    54
    """
    return config.forgetting_every or max(1, -(-levels // FORGETTING_POINTS))


def remeasured(learner: Learner, tables: Tables, judged: Judged, name: str) -> None:
    """A point of the forgetting curve: every level's sampled words so far judged again with
    the network as it is now, beside what they were just after their own level."""
    sizes = [len(sample) for sample in judged.samples]
    words_f1, words_exact = _judged_again(learner, tables, np.concatenate(judged.samples))
    bounds = np.cumsum([0, *sizes])
    parts = [slice(a, b) for a, b in pairwise(bounds)]
    f1 = np.array([words_f1[part].mean() for part in parts])
    exact = np.array([words_exact[part].mean() for part in parts])
    weights = np.array([level["words"] for level in judged.levels], dtype=np.float64)
    judged.curve.append(
        {
            "after": len(sizes) - 1,
            "name": name,
            "f1": f1.tolist(),
            "exact": exact.tolist(),
            "mean_f1": float(np.average(f1, weights=weights)),
            "mean_exact": float(np.average(exact, weights=weights)),
            "mean_f1_then": float(
                np.average([level["sampled"]["f1"] for level in judged.levels], weights=weights)
            ),
        }
    )


def _judged_again(
    learner: Learner, tables: Tables, units: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Each of ``units``' F1 and exactness with the network as it is now, forwarded and judged
    ``CHUNK`` words at a time (the chunks ``Learner.outputs`` makes): the outputs of every
    level's sample at once would be units x primitives floats, 1 GB more at the end of the
    first-senses WordNet (96,161 units x 2,735)."""
    threshold = learner.config.threshold
    chunks = [
        Fidelity.of(learner.outputs(chunk).numpy() > threshold, tables.expected(chunk))
        for chunk in np.split(units, range(CHUNK, len(units), CHUNK))
    ]
    return (
        np.concatenate([chunk.f1 for chunk in chunks]),
        np.concatenate([chunk.exact for chunk in chunks]),
    )


@dataclass
class Run:
    """A dictionary run: both networks, their figures so far, and where it is."""

    config: TrainingConfig
    seed: int
    transfer: Learner
    control: Learner
    judged: Judged = field(default_factory=Judged)
    control_judged: Judged = field(default_factory=Judged)
    done: int = 0
    """Levels complete."""
    seconds: float = 0.0
    """Training time so far, over every part of the run if it was resumed."""


def start(base: KnowledgeBase, config: TrainingConfig, seed: int) -> Run:
    """A fresh run: two networks from the same seed."""
    n_words, n_outputs = len(base.names), len(base.primitives)
    return Run(
        config,
        seed,
        Learner(n_words, n_outputs, config, seed),
        Learner(n_words, n_outputs, config, seed),
    )


def train(
    base: KnowledgeBase,
    run: Run,
    tables: Tables | None = None,
    told: Told | None = None,
    keep: Callable[[Run], None] | None = None,
) -> Run:
    """Train ``run`` through the rest of ``base``'s curriculum (``net.curriculum``'s loop);
    after each level ``told`` is told and ``keep`` may save the run (the state of a complete
    level)."""
    tables = (tables or Tables.of(base)).first(run.config.levels)
    threads = torch.get_num_threads()
    torch.set_num_threads(THREADS)

    def level_done(index: int, seconds: float) -> None:
        run.seconds += seconds
        if told is not None:
            told(index, seconds)

    try:
        through_levels(
            DictionaryLevels(base, run, tables),
            len(tables.levels),
            run.done,
            level_done,
            None if keep is None else lambda done: keep(run),
        )
    finally:
        torch.set_num_threads(threads)
    return run


class DictionaryLevels:
    """The dictionary run's curriculum (``net.curriculum.Curriculum``): targets by grounding
    transfer for the transfer network and the symbolic sets for the control, both trained by
    minibatches, both judged."""

    def __init__(self, base: KnowledgeBase, run: Run, tables: Tables) -> None:
        self.base, self.run, self.tables = base, run, tables
        self.every = forgetting_every(run.config, len(tables.levels))

    def targets(self, index: int) -> tuple[torch.Tensor, torch.Tensor]:
        """The transfer network's targets, and the control's (the symbolic sets)."""
        tables = self.tables
        units = tables.levels[index]
        expected = torch.from_numpy(tables.expected(units).astype(np.float32))
        if index == 0:
            direct = torch.zeros_like(expected)
            direct[torch.arange(len(units)), torch.from_numpy(tables.primitive_of[units])] = 1.0
            return direct, expected
        config, learner = self.run.config, self.run.transfer
        made = transfer_targets(
            self.base,
            self.base.levels[index].words,
            lambda used: learner.outputs(used).numpy()[None],
            config.combine,
            config.threshold,
        )
        return torch.from_numpy(made[0].astype(np.float32)), expected

    def learn(self, index: int, targets: tuple[torch.Tensor, torch.Tensor]) -> None:
        config, units = self.run.config, self.tables.levels[index]
        passes = config.grounding_epochs if index == 0 else config.epochs
        self.run.transfer.train_level(units, targets[0], passes)
        self.run.control.train_level(units, targets[1], passes)

    def judge(self, index: int, targets: tuple[torch.Tensor, torch.Tensor], seconds: float) -> None:
        run, tables = self.run, self.tables
        threshold = run.config.threshold
        learned = np.concatenate(tables.levels[: index + 1])
        target_fidelity = Fidelity.of(targets[0].numpy() > threshold, targets[1].numpy() > 0)
        record = _level_header(self.base, tables, index)
        run.judged.levels.append(
            {
                **record,
                **judge_level(run.transfer, tables, index, learned, run.judged),
                "target": target_fidelity.means(),
                "seconds": round(seconds, 3),
            }
        )
        run.control_judged.levels.append(
            {**record, **judge_level(run.control, tables, index, learned, run.control_judged)}
        )
        if (index + 1) % self.every == 0 or index + 1 == len(tables.levels):
            name = self.base.levels[index].name
            remeasured(run.transfer, tables, run.judged, name)
            remeasured(run.control, tables, run.control_judged, name)
        run.done = index + 1


def _level_header(base: KnowledgeBase, tables: Tables, index: int) -> dict[str, Any]:
    sizes = tables.expected(tables.levels[index]).sum(axis=1)
    return {
        "name": base.levels[index].name,
        "index": index,
        "words": len(tables.levels[index]),
        "primitives": {"median": float(np.median(sizes)), "max": int(sizes.max())},
    }


MEASURES = ("precision", "recall", "f1", "exact", "discriminability")


def overall(levels: Sequence[dict[str, Any]]) -> dict[str, float]:
    """The figures over every word of the lexicon (each level weighted by its words), and the
    F1 and exact of the sampled words at the end."""
    weights = np.array([level["words"] for level in levels], dtype=np.float64)
    out = {
        name: float(np.average([level[name] for level in levels], weights=weights))
        for name in MEASURES
    }
    if all("at_end" in level for level in levels):
        for name in ("f1", "exact"):
            out[f"{name}_at_end"] = float(
                np.average([level["at_end"][name] for level in levels], weights=weights)
            )
    return out


def finish(base: KnowledgeBase, run: Run) -> dict[str, Any]:
    """The report of a run trained to its end: per level (``levels``, with ``at_end`` the last
    point of the forgetting curve), over the lexicon (``overall``) and the forgetting curve
    (``forgetting``), for transfer and, under ``control``, for the control."""
    for judged in run.judged, run.control_judged:
        last = judged.curve[-1]
        assert last["after"] == len(judged.levels) - 1, "finish a run trained to its end"
        for record, f1, exact in zip(judged.levels, last["f1"], last["exact"], strict=True):
            record["at_end"] = {"f1": f1, "exact": exact}
    return {
        "lexicon": {
            "name": base.lexicon.name,
            "content_hash": base.content_hash,
            "files": [source.path for source in base.lexicon.sources],
        },
        "model": run.config.model,
        "config": run.config.model_dump(),
        "seeds": [run.seed],
        "words": len(base.names),
        "primitives": len(base.primitives),
        "probe": {"words": PROBE, "pool": POOL},
        "overall": overall(run.judged.levels),
        "levels": run.judged.levels,
        "forgetting": run.judged.curve,
        "control": {
            "overall": overall(run.control_judged.levels),
            "levels": run.control_judged.levels,
            "forgetting": run.control_judged.curve,
        },
    }


def weights(learner: Learner) -> dict[str, np.ndarray]:
    """The learner's weights as ``DictionaryNet``'s state dict (float64, a seed axis first)."""
    return {
        name: tensor.numpy().astype(np.float64)[None] for name, tensor in learner.tensors.items()
    }
