"""Training the dictionary network on a grounded dictionary (``kb train --model dictionary``):
the run directory, its report and figure, and stopping and resuming from the last complete
level.

While a run trains, the state after its latest complete level is kept (at most every
``KEEP_SECONDS``) beside the output, in ``.NAME.progress/``; a run asked for again with the
same lexicon, config and seed resumes from there, and the directory goes once the run
directory is written. Another lexicon, config or seed starts afresh.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from safetensors.numpy import load as load_arrays
from safetensors.numpy import save as save_arrays

from groundwork import files
from groundwork.errors import GroundworkError
from kb.knowledge import KnowledgeBase
from net import scale
from net.checkpoint import write_network
from net.config import TrainingConfig
from net.curriculum import Progress

KEEP_SECONDS = 60.0
"""The least time between two saves of a run's progress."""
_STATE = "state.safetensors"
_META = "state.json"


@dataclass(frozen=True)
class DictionaryTraining:
    """A trained dictionary: the report, where it was written, and the level it resumed at."""

    summary: dict[str, Any]
    out: Path | None
    resumed_at: int
    """The first level trained by this call (0 for a fresh run)."""


def progress_directory(out: Path) -> Path:
    """Where a run writing ``out`` keeps its progress."""
    return out.parent / f".{out.name}.progress"


def train(
    base: KnowledgeBase,
    config: TrainingConfig,
    seed: int,
    out: Path | None,
    *,
    force: bool = False,
    progress: Progress | None = None,
) -> DictionaryTraining:
    """Train the dictionary network and its control on ``base`` (``net.scale``), resuming from
    the progress a stopped run left for ``out``; write the checkpoint, ``summary.json`` and
    ``depth.png`` to ``out`` as one run directory (unless ``out`` is None). ``progress`` is
    told of each level done."""
    if out is not None:
        files.check_run_output(out, force=force, kind="training run")
    settings = {
        "lexicon": base.content_hash,
        "config": config.model_dump(mode="json"),
        "seed": seed,
    }
    tables = scale.Tables.of(base)
    kept = progress_directory(out) if out is not None else None
    run = _resumed(kept, settings, base, config, seed) if kept else None
    run = run or scale.start(base, config, seed)
    resumed_at = run.done
    saved = time.monotonic()

    def keep(current: scale.Run) -> None:
        nonlocal saved
        if kept is not None and time.monotonic() - saved >= KEEP_SECONDS:
            _save(kept, settings, current)
            saved = time.monotonic()

    scale.train(base, run, tables, lambda index, seconds: progress and progress(1), keep)
    summary = {**scale.finish(base, run), "seconds": round(run.seconds, 3)}
    summary["resumed_at_level"] = resumed_at
    if out is not None:
        from net.figures import depth_figure

        with files.run_directory(out, force=force, kind="training run") as staging:
            write_network(
                staging,
                config=config,
                seed=seed,
                lexicon=base.lexicon,
                inputs=base.names,
                outputs=[word.name for word in base.primitives],
                arrays={name: array[0] for name, array in scale.weights(run.transfer).items()},
            )
            depth_figure(summary, staging / "depth.png")
            files.write_json(staging / "summary.json", summary)
        if kept is not None:
            shutil.rmtree(kept, ignore_errors=True)
    return DictionaryTraining(summary, out, resumed_at)


def _save(directory: Path, settings: dict[str, Any], run: scale.Run) -> None:
    """Keep ``run`` (after a complete level): the arrays of both networks, then the JSON that
    names their SHA-256, written last."""
    directory.mkdir(parents=True, exist_ok=True)
    arrays: dict[str, Any] = {}
    streams = {}
    for role, learner in (("transfer", run.transfer), ("control", run.control)):
        learned, data = learner.state()
        arrays |= {f"{role}/{name}": array for name, array in learned.items()}
        streams[role] = data
    for role, judged in (("transfer", run.judged), ("control", run.control_judged)):
        for k, sample in enumerate(judged.samples):
            arrays[f"{role}/sample/{k}"] = sample
    data = save_arrays(arrays)
    files.write_bytes(directory / _STATE, data)
    files.write_json(
        directory / _META,
        {
            "settings": settings,
            "state_sha256": hashlib.sha256(data).hexdigest(),
            "done": run.done,
            "seconds": run.seconds,
            "streams": streams,
            "levels": {"transfer": run.judged.levels, "control": run.control_judged.levels},
            "curves": {"transfer": run.judged.curve, "control": run.control_judged.curve},
        },
    )


def _resumed(
    directory: Path,
    settings: dict[str, Any],
    base: KnowledgeBase,
    config: TrainingConfig,
    seed: int,
) -> scale.Run | None:
    """The run kept in ``directory`` if it was made with ``settings`` and is whole; else None
    (and it is started afresh)."""
    try:
        meta = json.loads(files.read_text(directory / _META))
        if meta["settings"] != settings:
            return None
        data = files.read_bytes(directory / _STATE)
        if hashlib.sha256(data).hexdigest() != meta["state_sha256"]:
            return None
        arrays = load_arrays(data)
    except (GroundworkError, ValueError, KeyError, OSError):
        return None
    run = scale.start(base, config, seed)
    for role, learner, judged in (
        ("transfer", run.transfer, run.judged),
        ("control", run.control, run.control_judged),
    ):
        prefix = f"{role}/"
        learner.restore(
            {k[len(prefix) :]: v for k, v in arrays.items() if k.startswith(prefix)},
            meta["streams"][role],
        )
        judged.levels = meta["levels"][role]
        judged.curve = meta["curves"][role]
        judged.samples = [arrays[f"{role}/sample/{k}"] for k in range(len(judged.levels))]
    run.done = int(meta["done"])
    run.seconds = float(meta["seconds"])
    return run
