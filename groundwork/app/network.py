"""The grounding network's workflows: train a lexicon, activate a word of a checkpoint,
replicate the paper's experiment. Each takes models and paths and returns data; the ``kb``
command only renders it.

>>> import kb, net
>>> result = train(kb.load(), net.TrainingConfig(iterations=300), seeds=[0], out=None)
>>> [level["name"] for level in result.summary["levels"]]
['BG', 'HG1', 'HG2']
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Mapping, Sequence
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import kb
import net
import net.checkpoint
from groundwork import files
from groundwork.listing import counted
from kb.knowledge import KnowledgeBase
from kb.objects import Catalogue
from net import report
from net.curriculum import Progress
from net.readings import describe
from net.stuck import train_restarting
from net.summary import summarise

Meter = Callable[[str, int, int], AbstractContextManager[Progress | None]]
"""Given a label, the iterations to come and the number of seeds, a context that yields a
progress callback (or None): how a caller shows progress; the workflows never print."""

PAPER_FIGURES = {"BG": "fig3-BG.png", "HG1": "fig5-HG1.png", "HG2": "fig6-HG2.png"}
"""The paper's figure numbers for the RMSE of each stage."""


def no_meter(label: str, iterations: int, n_seeds: int) -> AbstractContextManager[None]:
    """No progress shown."""
    return nullcontext()


@dataclass(frozen=True)
class Training:
    """A trained lexicon: the run, its summary, how long it took and where it was written."""

    run: net.TrainingRun
    summary: dict[str, Any]
    seconds: float
    out: Path | None
    figures: bool


TRAIN_DEFAULTS: dict[str, object] = {"rehearse": True, "hidden": 16}
"""What ``kb train`` (``train_config``) sets unless the config file or an option says
otherwise: the reading that grounded every word of five lexicons best (``python
benchmarks/bench_train_defaults.py``, 20 seeds each: 98.9 % of words exact at the end, the
worst lexicon 94.7 %; rehearsal alone 92.8 %, the paper's reading 36.3 %; docs/network.md).
``kb replicate`` keeps the paper's reading, ``net.TrainingConfig()``."""


def train_config(
    path: Path | None = None, overrides: Mapping[str, object] | None = None
) -> net.TrainingConfig:
    """``kb train``'s config: ``net.load_config(path, overrides)`` over ``TRAIN_DEFAULTS``
    (each where neither the file, the overrides nor the architecture's defaults set it).

    >>> train_config().rehearse, train_config(overrides={"rehearse": False}).rehearse
    (True, False)
    >>> train_config(overrides={"model": "recurrent"}).learning_rate  # the architecture's own
    0.1
    """
    given = net.load_config(path, overrides).model_fields_set
    defaults = {key: value for key, value in TRAIN_DEFAULTS.items() if key not in given}
    return net.load_config(path, {**defaults, **(overrides or {})})


def default_output(base: KnowledgeBase) -> Path:
    """``runs/train-<lexicon name>``, the name made a safe file name."""
    return Path("runs") / f"train-{files.slug(base.lexicon.name, 'lexicon')}"


def train(
    base: KnowledgeBase,
    config: net.TrainingConfig,
    seeds: Sequence[int],
    out: Path | None,
    *,
    force: bool = False,
    figures: bool = False,
    objects: Catalogue | None = None,
    workers: int = 1,
    meter: Meter = no_meter,
) -> Training:
    """Train ``base`` once per seed and, unless ``out`` is None, write the checkpoints,
    ``summary.json`` and (with ``figures``) the RMSE figures to ``out`` as one run directory
    (refused before training if it holds anything and ``force`` is off). With ``objects``,
    also the perceptual pathway on that catalogue (``groundwork.app.decide``). ``workers``
    processes share the seeds, with the same result."""
    writing = files.run_directory(out, force=force, kind="training run") if out else nullcontext()
    with writing as staging:
        total = _iterations(base, config)
        with meter("", total, len(seeds)) as progress:
            started = time.perf_counter()
            run = net.train(base, config, seeds, progress, workers)
            seconds = time.perf_counter() - started
        summary = {**summarise(run), "seconds": round(seconds, 3)}
        perception = None
        if objects is not None:
            from groundwork.app.decide import train_perception

            perception = train_perception(objects, seeds)
            summary["perception"] = perception.as_json()
        if staging is not None:
            net.write_checkpoint(run, staging)
            if perception is not None:
                perception.save(staging)
            if figures:
                from net.figures import write_figures

                write_figures(run, staging)
            files.write_json(staging / "summary.json", summary)
    return Training(run, summary, seconds, out, figures)


@dataclass(frozen=True)
class Activation:
    """What a trained network produces for a word, beside the word's symbolic expansion."""

    word: str
    level: str
    seed: int | None
    architecture: str
    threshold: float
    steps: list[dict[str, float]]
    """The output units' activations, one mapping per step (one step for the 2011 network)."""
    generated: tuple[str, ...]
    """The primitives the network produces, in order (what the robot runs)."""
    expansion: tuple[str, ...]
    """The distinct primitives of the word's expansion, in order of first use."""
    sequence: tuple[str, ...]
    """The expansion's sequence, repeats included (``kb expand``)."""

    @property
    def grounded_exactly(self) -> bool:
        """The network produces exactly the expansion's primitives (order aside)."""
        return set(self.generated) == set(self.expansion)

    @property
    def sequence_exact(self) -> bool:
        """The network produces exactly the expansion's sequence."""
        return self.generated == self.sequence

    @property
    def legend(self) -> str:
        """What ``active`` and ``generated`` are, for this network's kind of output."""
        if len(self.steps) > 1:
            return (
                "each step's highest output is the primitive it produces; generated: those "
                "primitives up to END; 'active' (JSON): the first step's outputs above the "
                f"threshold {self.threshold:g}"
            )
        return f"active and generated: the outputs above the threshold {self.threshold:g}"

    def as_json(self) -> dict[str, Any]:
        """``kb activate --format json``: ``activations`` and ``active`` are the first step's
        (all of the 2011 network's outputs), ``generated`` the sequence produced, ``sequence``
        the expansion's; ``legend`` says so."""
        first = self.steps[0]
        return {
            "legend": self.legend,
            "word": self.word,
            "level": self.level,
            "seed": self.seed,
            "architecture": self.architecture,
            "threshold": self.threshold,
            "activations": first,
            "active": [name for name, value in first.items() if value > self.threshold],
            "steps": self.steps,
            "generated": list(self.generated),
            "expansion": list(self.expansion),
            "sequence": list(self.sequence),
            "grounded_exactly": self.grounded_exactly,
            "sequence_exact": self.sequence_exact,
        }


def activate(
    base: KnowledgeBase, word: str, checkpoint: Path, network_seed: int | None = None
) -> Activation:
    """The network of ``checkpoint`` (seed ``network_seed``, if it holds several) on ``word``."""
    base[word]  # an unknown word fails here, with a suggestion
    model = net.load_checkpoint(checkpoint, base, network_seed)
    expansion = base.expand(word)
    return Activation(
        word=word,
        level=kb.level_name(base.level_of(word)),
        seed=model.seed,
        architecture=model.config.model,
        threshold=model.config.threshold,
        steps=model.steps(word),
        generated=model.generate(word),
        expansion=expansion.primitives,
        sequence=expansion.sequence,
    )


@dataclass(frozen=True)
class Replication:
    """The paper's experiment: a summary per setup, and whether ``out`` already held it."""

    summaries: dict[str, dict[str, Any]]
    text: str
    """``replication.md``: the tables, as markdown."""
    out: Path
    kept: bool


def replication_setups(
    model: str = "mlp", presentation: str = "shuffled"
) -> dict[str, net.TrainingConfig]:
    """The configs a replication trains: the 2011 network without and with rehearsal and,
    with another ``model``, that architecture beside them (its own defaults, and those
    without rehearsal, so that its retention shows) and the 2011 network at that
    architecture's capacity and settings (``mlp-matched``: its hidden units, learning rate and
    rehearsal), the like-for-like comparison.

    >>> [(name, c.hidden, c.learning_rate, c.rehearse)
    ...  for name, c in replication_setups("recurrent").items()][-1]
    ('mlp-matched', 16, 0.1, True)
    """
    setups = {
        "no-rehearsal": net.TrainingConfig(presentation=presentation),
        "rehearsal": net.TrainingConfig(presentation=presentation, rehearse=True),
    }
    if model != "mlp":
        own = net.TrainingConfig(model=model, presentation=presentation)
        setups[model] = own
        if own.rehearse:
            setups[f"{model}-no-rehearsal"] = own.model_copy(update={"rehearse": False})
        setups["mlp-matched"] = net.TrainingConfig(
            presentation=presentation,
            **{key: getattr(own, key) for key in MATCHED},  # type: ignore[arg-type]
        )
    return setups


MATCHED = ("hidden", "learning_rate", "momentum", "rehearse", "iterations", "bias")
"""The settings the 2011 network takes from the other architecture for the matched comparison."""


def replicate(
    base: KnowledgeBase,
    seeds: Sequence[int],
    out: Path,
    *,
    model: str = "mlp",
    presentation: str = "shuffled",
    restarts: int = 0,
    force: bool = False,
    meter: Meter = no_meter,
) -> Replication:
    """Train every setup of ``replication_setups`` on ``base`` over ``seeds`` and write the
    replication to ``out`` whole; a complete replication already there, made with the same
    lexicon, seeds and settings, is kept (``kept``) unless ``force``. A stuck seed is trained
    again from new random streams up to ``restarts`` times (``net.stuck``)."""
    setups = replication_setups(model, presentation)
    settings = {
        "lexicon": base.content_hash,
        "seeds": list(seeds),
        "configs": {setup: config.model_dump(mode="json") for setup, config in setups.items()},
        "checkpoint_version": net.checkpoint.VERSION,
        "restart_budget": restarts,
    }
    summaries = None if force else _replication_made_with(out, settings)
    kept = summaries is not None
    if summaries is None:
        summaries = _replicate(base, setups, seeds, restarts, settings, out, force, meter)
    return Replication(summaries, replication_text(base, summaries), out, kept)


def replication_text(base: KnowledgeBase, summaries: dict[str, dict[str, Any]]) -> str:
    """The replication's tables, as markdown."""
    n = len(summaries["no-rehearsal"]["seeds"])
    parts = [f"# The paper's experiment on {base.lexicon.name}, {counted(n, 'seed')}"]
    for summary in summaries.values():
        parts.append(report.run_text(summary, summary["reading"]))
        parts.append(restart_text(summary["restarts"]))
    parts += ["## At the end of the curriculum, without and with rehearsal"]
    parts += [report.comparison_table(summaries)]
    if len(summaries) > 2:
        parts += [
            "## Each architecture at the end of the curriculum: RMSE, exact-set and "
            "exact-sequence fidelity, mean ± sd over seeds",
            report.architecture_table(summaries),
            "## Primitives and higher words apart, exact set and exact sequence apart "
            "(share of words over all seeds, at the end of the curriculum); compare an "
            "architecture with mlp-matched, the 2011 network at its capacity and settings",
            report.words_fidelity_table(summaries),
        ]
    return "\n\n".join(parts)


def restart_text(restarts: dict[str, Any]) -> str:
    """One line on the restarts of stuck seeds."""
    if not restarts["budget"]:
        return "No restarts: every seed is its first attempt."
    return (
        f"Restarts (criterion: {restarts['criterion']}; budget {restarts['budget']} a seed): "
        f"{counted(restarts['restarts'], 'restart')} of "
        f"{counted(restarts['restarted_seeds'], 'seed')}; "
        f"{counted(restarts['still_stuck'], 'seed')} still stuck after the budget. "
        "Seeds by restarts taken: "
        + ", ".join(f"{k}: {n}" for k, n in restarts["restarts_per_seed"].items())
        + ". Stuck on the first attempts (the rate per attempt): "
        + ", ".join(f"{stage} {stuck['count']}/{stuck['trials']}"
                    for stage, stuck in restarts["first_attempt_stuck"].items())
        + "."
    )


def _replicate(
    base: KnowledgeBase,
    setups: dict[str, net.TrainingConfig],
    seeds: Sequence[int],
    restarts: int,
    settings: dict[str, Any],
    out: Path,
    force: bool,
    meter: Meter,
) -> dict[str, dict[str, Any]]:
    """Train every setup and write the replication to ``out`` whole; its summaries.

    ``out`` is written as one run directory (refused at once if another process is writing
    it), each setup's checkpoint in it as a run directory of its own, ``settings.json`` last
    but the manifest, so a later run can tell whether ``out`` is the replication it asks for.
    """
    from net.figures import write_figures

    summaries = {}
    with files.run_directory(out, force=force, kind="replication") as staging:
        for setup, config in setups.items():
            with meter(setup, _iterations(base, config), len(seeds)) as progress:
                started = time.perf_counter()
                restarted = train_restarting(base, config, seeds, restarts, progress)
                seconds = time.perf_counter() - started
            run = restarted.run
            summaries[setup] = {
                **summarise(run),
                "reading": describe(config),
                "restarts": restarted.as_dict(),
                "seconds": round(seconds, 3),
            }
            with files.run_directory(staging / setup, kind="checkpoint") as checkpoint:
                net.write_checkpoint(run, checkpoint)
                files.write_json(checkpoint / "summary.json", summaries[setup])
                if setup != "no-rehearsal":
                    write_figures(run, checkpoint)
            if setup == "no-rehearsal":
                write_figures(run, staging, PAPER_FIGURES)
        files.write_text(staging / "replication.md", replication_text(base, summaries) + "\n")
        files.write_json(staging / "replication.json", summaries)
        files.write_json(staging / _SETTINGS, settings)
    return summaries


_SETTINGS = "settings.json"
"""What a replication was made with: the lexicon's hash, the seeds, the configs."""


def _replication_made_with(out: Path, settings: dict[str, Any]) -> dict[str, Any] | None:
    """The summaries of the complete replication in ``out``, if it was made with ``settings``
    and every file of it is the one written (a truncated checkpoint is no replication kept)."""
    if not (out / files.MANIFEST).is_file():
        return None
    manifest = files.check_complete(out, kind="replication", verify=True)  # damage is said
    if not {_SETTINGS, "replication.json"} <= manifest.files.keys():
        return None
    try:
        made_with = json.loads(files.read_text(out / _SETTINGS))
        summaries = json.loads(files.read_text(out / "replication.json"))
    except ValueError:
        return None
    return summaries if made_with == settings else None


def _iterations(base: KnowledgeBase, config: net.TrainingConfig) -> int:
    """How many iterations the progress callback will be told of in all."""
    return len(base.levels) * config.iterations
