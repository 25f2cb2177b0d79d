"""The paper's decision (Section III.A), end to end: the robot perceives an object, the
perceptual pathway judges how much it is liked, and the robot runs ACCEPT or REJECT.

Every function returns data and prints nothing; ``kb decide`` and ``kb train --objects``
render what these return. A robot episode is too long for a doctest; docs/python.md runs
this example (``tests/test_docs.py``)::

    result = decide(object_name="HEAVY_BLUE_BLOCK", options=RunOptions(robot="panda"))
    result.decision, result.achieved       # ('REJECT', True)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from groundwork.errors import UnknownNameError, UsageError
from kb.objects import Catalogue, CatalogueObject, load_catalogue
from net.perception import PathwayConfig, decision_accuracy, encode, likeness_rmse, train_pathway

if TYPE_CHECKING:
    from groundwork.app.robot import RunResult
    from groundwork.yamlread import Mapping
    from net.perception import Pathway
    from net.perception_checkpoint import CatalogueRef
    from sim import Episode, RunOptions, Scene, Simulator
    from sim.perception import Features

DEFAULT_THRESHOLD = 0.5
"""An object whose predicted likeness is at least this is accepted."""


# -- training the pathway ---------------------------------------------------------------------


@dataclass(frozen=True)
class PerceptionRun:
    """Perceptual pathways trained on a catalogue's training objects, one per seed, with their
    held-out figures (judging the held-out objects from the catalogue's own properties)."""

    catalogue: Catalogue
    pathway: Pathway
    held_out_accuracy: np.ndarray
    """(seeds,) fraction of held-out objects decided as their label decides them."""
    held_out_rmse: np.ndarray
    """(seeds,) RMSE of the predicted likeness against the held-out labels."""
    threshold: float = DEFAULT_THRESHOLD

    def save(self, directory: Path) -> list[Path]:
        """Write the pathway into ``directory`` (its own two files; see
        :mod:`net.perception_checkpoint`)."""
        from net.perception_checkpoint import save_pathway

        return save_pathway(
            self.pathway, catalogue_ref(self.catalogue), directory,
            self.held_out_accuracy, self.held_out_rmse,
        )  # fmt: skip

    def as_json(self) -> dict[str, object]:
        return {
            "catalogue": self.catalogue.name,
            "content_hash": self.catalogue.content_hash,
            "training_objects": len(self.catalogue.training),
            "held_out_objects": len(self.catalogue.testing),
            "seeds": list(self.pathway.seeds),
            "held_out_accuracy": _mean_sd(self.held_out_accuracy),
            "held_out_rmse": _mean_sd(self.held_out_rmse),
        }


def catalogue_ref(catalogue: Catalogue) -> CatalogueRef:
    from net.perception_checkpoint import CatalogueRef

    return CatalogueRef(
        name=catalogue.name,
        content_hash=catalogue.content_hash,
        path=Path(catalogue.path).name,  # a name, never a home directory in a shared run
    )


def object_inputs(objects: Sequence[CatalogueObject]) -> np.ndarray:
    """The pathway's input vectors of catalogue objects (their own, true, properties)."""
    return np.array([encode(o.mass, o.size, o.colour, o.shape) for o in objects])


def labels(objects: Sequence[CatalogueObject], catalogue: Catalogue) -> np.ndarray:
    """The likeness labels of ``objects``; a catalogue object without one is an error."""
    missing = [o.name for o in objects if o.likeness is None]
    if missing:
        raise UsageError(
            f"{catalogue.path}: {len(missing)} object(s) to train on or judge against have no "
            f"likeness label ({', '.join(missing[:5])}{', ...' if len(missing) > 5 else ''}); "
            "label every object (likeness: 0..1) or hold it out"
        )
    return np.array([o.likeness for o in objects], dtype=np.float64)


def train_perception(
    catalogue: Catalogue,
    seeds: Sequence[int] = (0,),
    config: PathwayConfig | None = None,
    threshold: float = DEFAULT_THRESHOLD,
) -> PerceptionRun:
    """Train the perceptual pathway on the catalogue's training objects, one network per seed,
    and judge its held-out objects."""
    training, testing = catalogue.training, catalogue.testing
    if not training:
        raise UsageError(f"{catalogue.path}: every object is held out; none is left to train on")
    pathway = train_pathway(
        object_inputs(training), labels(training, catalogue), list(seeds), config
    )
    if testing:
        truth = labels(testing, catalogue)
        predicted = pathway.likeness(object_inputs(testing))
        accuracy = decision_accuracy(predicted, truth, threshold)
        rmse = likeness_rmse(predicted, truth)
    else:
        accuracy = rmse = np.full(len(pathway.seeds), np.nan)
    return PerceptionRun(catalogue, pathway, accuracy, rmse, threshold)


# -- perceiving ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Perception:
    """One PERCEIVE episode: the features measured, or why they could not be."""

    episode: Episode
    features: Features | None
    failure: str | None


def perceive(
    scene: Scene, options: RunOptions | None = None, simulator: Simulator | None = None
) -> Perception:
    """Let the options' robot perceive the object of ``scene`` (PERCEIVE, one episode, the
    object placed by the options' seed); the options' frames and video record it (refused if
    they exist, unless ``force``), from their ``camera`` at their ``size``; their ``hand`` is
    how it holds, when it has a choice (iCub: ``"fingers"`` or ``"magnet"``). With
    ``simulator`` (built for that robot, ``scene`` and hand) PERCEIVE runs in its world,
    restarted for this episode, which goes on afterwards from where PERCEIVE left it."""
    import sim
    from groundwork.app.robot import check_outputs
    from sim.perception import Features

    options = options or sim.RunOptions()
    check_outputs(options.frames, options.video, None, options.force)
    if simulator is None:
        episode = sim.simulate(["perceive"], replace(options, scene=scene))
    else:
        episode = _record(simulator, ["perceive"], scene, options)
    action = episode.actions[0]
    if not action.achieved:
        return Perception(episode, None, action.reason)
    return Perception(episode, Features.from_measured(action.measured), None)


def _record(simulator: Simulator, plan: list[str], scene: Scene, options: RunOptions) -> Episode:
    """One episode of ``simulator`` with ``scene``'s object placed by the options' seed,
    recorded as they say."""
    from sim.recording import FrameRecorder

    if options.frames is None and options.video is None:
        return simulator.run(plan, options.seed, scene=scene, target=options.object)
    recorder = FrameRecorder(options.camera, options.frames, options.video, size=options.size,
                             force=options.force)  # fmt: skip
    with recorder:
        episode = simulator.run(plan, options.seed, scene=scene, observers=[recorder],
                                target=options.object)  # fmt: skip
    return replace(episode, files=tuple(recorder.written))


def scene_of(obj: CatalogueObject) -> Scene:
    """A scene with the catalogue object ``obj`` on the table (default table and region)."""
    import sim

    return sim.Scene(object=sim.SceneObject(**_properties(obj)))


def _properties(obj: CatalogueObject) -> dict[str, object]:
    """A catalogue object's properties as a scene's object gives them."""
    return {
        "shape": obj.shape,
        "size": obj.size,
        "mass": obj.mass,
        "colour": (*obj.colour, 1.0),
        "friction": obj.friction,
    }


SCENE_REFERENCE_KEYS = ("from", "name", "region", "position")
"""What a scene's ``object:`` may give when it names a catalogue object."""


def load_scene_file(path: Path) -> tuple[CatalogueObject | None, Scene]:
    """The scene in ``path``, and the catalogue object it names, if it names one::

        object: {from: objects.yaml, name: RED_BALL}   # + region: or position: if wanted

    ``from`` is relative to the scene file's directory. Without ``from``, the file is an
    ordinary scene (``sim.load_scene``) and the object's properties are its own.
    """
    from pydantic import ValidationError

    import sim
    from groundwork import yamlread
    from groundwork.yamlmodel import to_python

    root, problems = yamlread.read(path)
    node = _object_reference(root) if not problems else None
    if node is None:  # an ordinary scene, or one whose problems sim reports
        return None, sim.load_scene(path)
    data = to_python(root, problems)
    assert isinstance(data, dict)
    reference = dict(data["object"])
    unknown = sorted(set(reference) - set(SCENE_REFERENCE_KEYS))
    if unknown or "name" not in reference:
        problem = (
            "a catalogue object's properties come from the catalogue, not the scene "
            f"({', '.join(unknown)})"
            if unknown
            else "object: names a catalogue (from:) but no object (name:)"
        )
        raise sim.SceneError(f"{problem}; object: takes {', '.join(SCENE_REFERENCE_KEYS)}",
                             str(path), node.line)  # fmt: skip
    catalogue = load_catalogue(path.parent / str(reference.pop("from")))
    try:
        obj = catalogue[str(reference.pop("name"))]
    except UnknownNameError as error:
        raise sim.SceneError(str(error), str(path), node.line) from None
    data["object"] = {**_properties(obj), **reference}
    try:
        return obj, sim.Scene.model_validate(data)
    except ValidationError as error:
        first = error.errors()[0]
        where = ".".join(str(part) for part in first["loc"]) or "scene"
        raise sim.SceneError(f"{where}: {first['msg']}", str(path), node.line) from None


def _object_reference(root: object) -> Mapping | None:
    """The ``object:`` mapping of a scene if it names a catalogue (``from:``), else None."""
    from groundwork.yamlread import Mapping, Scalar

    if not isinstance(root, Mapping):
        return None
    for key, value in root.items:
        is_object = isinstance(key, Scalar) and key.value == "object"
        if is_object and isinstance(value, Mapping) and _names_catalogue(value):
            return value
    return None


def _names_catalogue(node: Mapping) -> bool:
    from groundwork.yamlread import Scalar

    return any(isinstance(key, Scalar) and key.value == "from" for key, _ in node.items)


# -- deciding -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Decision:
    """What ``decide`` did: what the robot perceived, what the object is, how much it is liked,
    the word chosen and its episode. Without features (perception failed) there is no
    likeness, no decision and no episode of a word."""

    object: str | None
    true: Features
    perception: Perception
    likeness: float | None
    threshold: float
    decision: str | None
    """ACCEPT or REJECT (or the lexicon's own decision words)."""
    run: RunResult | None
    """The chosen word run on the robot (``groundwork.app.robot.run_word``)."""
    trained: PerceptionRun | None
    """The pathway trained for this decision (None when it came from a checkpoint)."""
    network_seed: int
    placed_back: str | None = None
    """Why and where the experimenter put the object back before the word ran (it was no
    longer at rest on the table after PERCEIVE); None: it ran where PERCEIVE set it down."""

    @property
    def episode(self) -> Episode | None:
        """The chosen word's episode."""
        return self.run.episode if self.run is not None else None

    @property
    def achieved(self) -> bool:
        """A decision was made and every outcome of the chosen word was achieved."""
        return self.run is not None and self.run.achieved


def decide(
    paths: Sequence[Path] = (),
    *,
    object_name: str | None = None,
    objects: Path | None = None,
    scene_path: Path | None = None,
    checkpoint: Path | None = None,
    network_seed: int | None = None,
    threshold: float = DEFAULT_THRESHOLD,
    decisions: tuple[str, str] | None = None,
    options: RunOptions | None = None,
    on_stage: Callable[[str], None] | None = None,
) -> Decision:
    """Perceive the object (catalogue ``object_name``; or, with ``scene_path``, the scene's object
    of that name, default its first, among the others, which are judged too), judge
    it with the perceptual pathway (from ``checkpoint``, or trained now on the catalogue), and
    run ACCEPT or REJECT (``decisions`` or the catalogue's ``decisions:``) as ``options`` say
    (:class:`sim.options.RunOptions`: the robot, the seed placing the object, the hand, the
    recordings; their scene is the object's).

    The chosen word is expanded symbolically, or, with ``checkpoint``, by the trained word
    network; ``on_stage`` is told, in words, as each stage begins (training the pathway,
    perceiving, running the word), once everything was checked. The options' frames and video
    record both episodes: PERCEIVE's under a ``perceive`` name beside the word's.

    Perception and the word are one continuous world: the word runs where PERCEIVE left the
    robot and the object (set down where it was lifted), without a restart. Only if the
    object is no longer at rest on the table then (a ball that rolled away, or off the
    table) does the experimenter put it back where it was shown, at rest; the decision says
    so (``placed_back``).
    """
    import kb

    catalogue = load_catalogue(objects)
    if object_name is None and scene_path is None:
        raise UsageError("name one object: a catalogue object, or a scene file with an object")
    import sim

    target = None
    if scene_path is None:
        assert object_name is not None
        obj = catalogue[object_name]
        scene = scene_of(obj)
    else:
        obj, scene = load_scene_file(scene_path)
        target = object_name
    try:
        if scene.named(target) is None:
            raise UsageError(f"{scene_path}: the scene has no object to decide about")
    except sim.SceneError as error:
        raise sim.SceneError(str(error), str(scene_path)) from None
    options = replace(options or sim.RunOptions(), object=target)
    accept, reject = decisions or catalogue.decisions
    base = kb.load(list(paths) or None)
    for word in (accept, reject):
        if word not in base:
            raise UsageError(
                f"the lexicon has no decision word {word}; give a lexicon that defines "
                f"{accept} and {reject}, or name its own decision words"
            )
    stage = on_stage or (lambda message: None)
    if checkpoint is None:
        stage(f"no --checkpoint: training the perceptual pathway on {catalogue.path}")
    trained, pathway, used_seed = _pathway(catalogue, checkpoint, network_seed, threshold)
    from groundwork.app.robot import run_word
    from sim.perception import put_back

    true = _true_features(scene, target)
    name = obj.name if obj is not None else target
    with sim.Simulator(options.robot, scene, hand=options.hand) as simulator:
        stage(f"{options.robot} perceives the object (PERCEIVE: looks, lifts and weighs it)")
        perception = perceive(scene, _recordings(options, "perceive"), simulator)
        if perception.features is None:
            return Decision(name, true, perception, None, threshold, None, None, trained,
                            used_seed)  # fmt: skip
        f = perception.features
        likeness = float(pathway.likeness([encode(f.mass, f.size, f.colour, f.shape)])[0, 0])
        word = accept if likeness >= threshold else reject
        start = perception.episode.object_start
        assert start is not None
        placed_back = put_back(simulator.world, start)
        stage(f"likeness {likeness:.2f}: {options.robot} runs {word}")
        run = run_word(
            base, word, _recordings(options, word), checkpoint=checkpoint,
            network_seed=used_seed if checkpoint else None, simulator=simulator,
        )  # fmt: skip
    return Decision(name, true, perception, likeness, threshold, word, run, trained, used_seed,
                    placed_back)  # fmt: skip


def _pathway(
    catalogue: Catalogue, checkpoint: Path | None, network_seed: int | None, threshold: float
) -> tuple[PerceptionRun | None, Pathway, int]:
    if checkpoint is None:
        run = train_perception(catalogue, [network_seed or 0], threshold=threshold)
        return run, run.pathway, run.pathway.seeds[0]
    from net.perception_checkpoint import load_pathway

    pathway, _ = load_pathway(checkpoint, catalogue.content_hash, network_seed)
    return None, pathway, pathway.seeds[0]


def _recordings(options: RunOptions, name: str) -> RunOptions:
    """The options of one episode of a decision: its frames in ``frames/NAME/``, the video
    for the word (``STEM-perceive.SUFFIX`` for PERCEIVE)."""
    shown = name.lower()
    frames = options.frames / shown if options.frames is not None else None
    video = options.video
    if video is not None and shown == "perceive":
        video = video.with_name(f"{video.stem}-perceive{video.suffix}")
    return replace(options, frames=frames, video=video)


def _true_features(scene: Scene, target: str | None) -> Features:
    from sim.perception import Features

    spec = scene.named(target)
    assert spec is not None
    shape = "cube" if spec.shape == "box" else spec.shape
    return Features(spec.mass, spec.width, tuple(spec.colour[:3]), shape)  # type: ignore[arg-type]


def _mean_sd(values: np.ndarray) -> dict[str, float]:
    return {"mean": float(np.mean(values)), "sd": float(np.std(values))}
