"""Checkpoints: a directory with, for each seed, ``seed-K.safetensors`` (the weights) and
``seed-K.json`` (lexicon hash, unit order, config, seed, per-level results).

Nothing is ever unpickled. Loading checks the lexicon's content hash, so a network is never
silently used with a lexicon it was not trained on.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import NoReturn

import torch
from pydantic import BaseModel, ConfigDict, ValidationError
from safetensors import SafetensorError, safe_open
from safetensors.torch import save_file

from kb.knowledge import KnowledgeBase
from net.config import TrainingConfig
from net.errors import CheckpointError
from net.model import GroundedNet
from net.results import LevelResult, TrainingRun

FORMAT = "groundwork-net-checkpoint"
VERSION = 1
_NAME = re.compile(r"^seed-(\d+)\.json$")
_STRICT = ConfigDict(frozen=True, extra="forbid")


class LexiconRef(BaseModel):
    model_config = _STRICT
    name: str
    content_hash: str
    files: list[str]
    """The lexicon's files, as given when it was trained."""


class LevelRecord(BaseModel):
    """One level's results for one seed, as written in ``seed-K.json``."""

    model_config = _STRICT
    name: str
    words: list[str]
    final_rmse: float
    retention: dict[str, float]
    """RMSE of every level so far at the end of this stage, against its own targets."""
    fidelity: dict[str, float]
    """Fraction of every level's words whose active outputs are exactly their expansion's."""
    grounded_exactly: dict[str, bool]
    """Every word learned so far: active outputs exactly its expansion's, after this stage."""
    target_exact: dict[str, bool]
    """This level's words: the target had exactly the expansion's primitives above 0.5."""
    iterations: list[int]
    curves: dict[str, list[float]]
    """RMSE of every level so far, sampled at ``iterations`` of this stage."""


class CheckpointMeta(BaseModel):
    """The JSON half of one seed's checkpoint."""

    model_config = _STRICT
    format: str
    version: int
    seed: int
    lexicon: LexiconRef
    inputs: list[str]
    outputs: list[str]
    config: TrainingConfig
    weights: str
    levels: list[LevelRecord]


def save_checkpoint(run: TrainingRun, directory: Path, *, overwrite: bool = False) -> list[Path]:
    """Write every seed of ``run`` into ``directory``; returns the JSON files written.

    A directory that already holds a checkpoint is an error unless ``overwrite``, which first
    removes the old seeds so none of them lingers beside the new ones.
    """
    check_output_directory(directory, overwrite=overwrite)
    directory.mkdir(parents=True, exist_ok=True)
    for path in _seed_files(directory).values():
        path.unlink()
        path.with_suffix(".safetensors").unlink(missing_ok=True)
    written = []
    for k, seed in enumerate(run.seeds):
        weights = f"seed-{seed}.safetensors"
        tensors = {
            name: torch.from_numpy(array[k]).contiguous() for name, array in run.weights.items()
        }
        save_file(tensors, directory / weights, metadata=_tag(run.lexicon.content_hash, seed))
        meta = CheckpointMeta(
            format=FORMAT,
            version=VERSION,
            seed=seed,
            lexicon=LexiconRef(
                name=run.lexicon.name,
                content_hash=run.lexicon.content_hash,
                files=[source.path for source in run.lexicon.sources],
            ),
            inputs=list(run.words),
            outputs=list(run.primitives),
            config=run.config,
            weights=weights,
            levels=[_level_record(run, level, k) for level in run.levels],
        )
        path = directory / f"seed-{seed}.json"
        path.write_text(meta.model_dump_json(indent=1) + "\n", encoding="utf-8")
        written.append(path)
    return written


def check_output_directory(directory: Path, *, overwrite: bool = False) -> None:
    """Raise ``CheckpointError`` if ``directory`` cannot take a new checkpoint: it is a file, or
    it holds a checkpoint already and ``overwrite`` is off (so a long run fails before it
    starts, not after)."""
    if directory.exists() and not directory.is_dir():
        raise CheckpointError(directory, "is a file", "give a directory for the checkpoint")
    old = _seed_files(directory) if directory.is_dir() else {}
    if old and not overwrite:
        raise CheckpointError(
            directory,
            f"already holds a checkpoint ({len(old)} seeds)",
            "choose another output directory, or overwrite it (--force)",
        )


def load_checkpoint(directory: Path, base: KnowledgeBase, seed: int | None = None) -> GroundedNet:
    """The network of ``seed`` saved in ``directory`` (the only one there if ``seed`` is None).

    Raises ``CheckpointError`` for a missing or damaged checkpoint, an ambiguous or absent
    seed, or a checkpoint trained on another lexicon than ``base``.
    """
    meta, path = read_meta(directory, seed)
    if meta.lexicon.content_hash != base.content_hash:
        raise CheckpointError(
            path,
            f"trained on lexicon {meta.lexicon.name!r} (content hash "
            f"{meta.lexicon.content_hash[:12]}), not on this one ({base.lexicon.name!r}, "
            f"{base.content_hash[:12]})",
            f"give the lexicon it was trained on ({', '.join(meta.lexicon.files)}), or train "
            "on this one (kb train)",
        )
    primitives = [word.name for word in base.primitives]
    if meta.inputs != list(base.names) or meta.outputs != primitives:
        _damaged(path, "its input or output units are not the lexicon's")
    net = GroundedNet(
        base.names, primitives, meta.config, seed=meta.seed, lexicon_hash=base.content_hash
    )
    weights = path.with_name(meta.weights)
    try:
        with safe_open(weights, framework="pt") as handle:
            tag = handle.metadata() or {}
            tensors = {name: handle.get_tensor(name) for name in handle.keys()}  # noqa: SIM118
    except (OSError, SafetensorError) as error:
        _damaged(weights, f"cannot read the weights ({error})")
    if tag != _tag(meta.lexicon.content_hash, meta.seed):
        _damaged(weights, "the weights belong to another checkpoint")
    expected = {name: tuple(p.shape) for name, p in net.state_dict().items()}
    found = {name: tuple(t.shape) for name, t in tensors.items()}
    if found != expected:
        _damaged(weights, f"tensors {found}, expected {expected}")
    net.load_state_dict({name: t.to(torch.float64) for name, t in tensors.items()})
    return net


def read_meta(directory: Path, seed: int | None = None) -> tuple[CheckpointMeta, Path]:
    """The JSON half of a seed's checkpoint and its path, checked; see ``load_checkpoint``."""
    if not directory.is_dir():
        problem = (
            "is a file, not a checkpoint directory"
            if directory.exists()
            else "no such checkpoint directory"
        )
        raise CheckpointError(directory, problem, "give the --out directory of kb train")
    files = _seed_files(directory)
    if not files:
        raise CheckpointError(
            directory, "holds no checkpoint (no seed-K.json)", "train one with kb train --out"
        )
    seeds = sorted(files)
    if seed is None and len(seeds) > 1:
        raise CheckpointError(
            directory,
            f"holds {len(seeds)} seeds ({_spans(seeds)})",
            "choose one (--seed; for kb run, --network-seed)",
        )
    chosen = seeds[0] if seed is None else seed
    if chosen not in files:
        raise CheckpointError(
            directory,
            f"has no seed {chosen}; it holds {_spans(seeds)}",
            "choose one of those (--seed; for kb run, --network-seed)",
        )
    path = files[chosen]
    try:
        meta = CheckpointMeta.model_validate_json(path.read_bytes())
    except OSError as error:
        _damaged(path, f"cannot be read ({error.strerror or error})")
    except ValidationError as error:
        first = error.errors()[0]
        where = ".".join(map(str, first["loc"]))
        _damaged(path, f"{where}: {first['msg']}" if where else first["msg"])
    if meta.format != FORMAT or meta.version != VERSION:
        _damaged(
            path,
            f"format {meta.format!r} version {meta.version}, expected {FORMAT!r} version {VERSION}",
        )
    if meta.seed != chosen:
        _damaged(path, f"it says seed {meta.seed}")
    return meta, path


def _level_record(run: TrainingRun, level: LevelResult, k: int) -> LevelRecord:
    earlier = [result.level for result in run.levels[: level.level.index + 1]]
    return LevelRecord(
        name=level.name,
        words=list(level.level.words),
        final_rmse=float(level.final_rmse[k]),
        retention={lv.name: float(level.retention[k, j]) for j, lv in enumerate(earlier)},
        fidelity={lv.name: float(level.fidelity[k, j]) for j, lv in enumerate(earlier)},
        grounded_exactly={
            word: bool(exact[k, i])
            for lv, exact in zip(earlier, level.exact, strict=True)
            for i, word in enumerate(lv.words)
        },
        target_exact={
            word: bool(level.target_exact[k, i]) for i, word in enumerate(level.level.words)
        },
        iterations=level.iterations.tolist(),
        curves={lv.name: level.curves[k, j].tolist() for j, lv in enumerate(earlier)},
    )


def _seed_files(directory: Path) -> dict[int, Path]:
    found = {}
    for path in directory.glob("seed-*.json"):
        match = _NAME.match(path.name)
        if match:
            found[int(match.group(1))] = path
    return found


def _tag(content_hash: str, seed: int) -> dict[str, str]:
    """What the safetensors header says, so a weights file cannot be paired with another JSON."""
    return {"format": FORMAT, "content_hash": content_hash, "seed": str(seed)}


def _spans(seeds: list[int]) -> str:
    """``0-29`` for a run of seeds, ``0-3, 7`` for gaps.

    >>> _spans([0, 1, 2, 3, 7, 9, 10])
    '0-3, 7, 9-10'
    """
    spans: list[list[int]] = []
    for seed in seeds:
        if spans and seed == spans[-1][-1] + 1:
            spans[-1].append(seed)
        else:
            spans.append([seed])
    return ", ".join(f"{s[0]}-{s[-1]}" if len(s) > 1 else str(s[0]) for s in spans)


def _damaged(path: Path, problem: str) -> NoReturn:
    raise CheckpointError(path, f"damaged checkpoint: {problem}", "train it again (kb train)")
