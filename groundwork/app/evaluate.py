"""Success rates over many episodes: every word of a lexicon run over N seeds and randomised
scenes, the rate of every motor program and of the whole word, per word and per level, each
with a 95 % Wilson interval, and the failure reasons counted.

Episode k of every word runs in the scene seed k draws (:class:`sim.scene_ranges.SceneRanges`)
with the object placed by seed k; an episode is the same whether it runs alone, after others
on the same loaded robot, or on another worker, so the report is the same for any number of
workers. Workers are Ray actors, each keeping one robot loaded (local Ray by default, an
existing cluster with ``address``); one worker runs in this process, without Ray.

>>> import kb
>>> report = evaluate(kb.load(), words=["SMILE"], seeds=2, workers=1)
>>> report.words[0].word_rate.successes, report.words[0].word_rate.trials
(2, 2)
"""

from __future__ import annotations

import re
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from groundwork.app.robot import plan_word
from groundwork.errors import MissingPackageError, UsageError
from groundwork.listing import counted
from kb.knowledge import KnowledgeBase

if TYPE_CHECKING:
    from sim.scene import Scene
    from sim.scene_ranges import SceneRanges

CONFIDENCE = 0.95
CHUNK = 4
"""Episodes a worker is given at a time (small: the slowest worker finishes last)."""


@dataclass(frozen=True)
class Rate:
    """``successes`` of ``trials``, with its 95 % Wilson score interval.

    >>> Rate(9, 10).interval
    (0.596, 0.982)
    """

    successes: int
    trials: int

    @property
    def rate(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    @property
    def interval(self) -> tuple[float, float]:
        """(low, high) of the Wilson score interval at 95 %, rounded to 3 places."""
        if not self.trials:
            return (0.0, 1.0)
        from scipy.stats import binomtest

        ci = binomtest(self.successes, self.trials).proportion_ci(CONFIDENCE, method="wilson")
        return (round(float(ci.low), 3), round(float(ci.high), 3))

    def as_json(self) -> dict[str, object]:
        low, high = self.interval
        return {
            "successes": self.successes,
            "trials": self.trials,
            "rate": round(self.rate, 4),
            "ci95": [low, high],
        }

    def __str__(self) -> str:
        low, high = self.interval
        return f"{self.rate:.1%} [{low:.1%}, {high:.1%}]"

    def short(self) -> str:
        """The rate and its interval in whole percents.

        >>> Rate(9, 10).short()
        '90% [60-98]'
        """
        low, high = self.interval
        return f"{self.rate:.0%} [{low * 100:.0f}-{high * 100:.0f}]"


@dataclass(frozen=True)
class Job:
    """One episode to run: a word's motor programs with seed ``seed`` in ``scene``."""

    index: int
    word: str
    seed: int
    motors: tuple[str, ...]
    scene: Scene


@dataclass(frozen=True)
class Result:
    """What an episode gives the report: whether each action achieved its outcome, and why."""

    index: int
    achieved: tuple[bool, ...]
    reasons: tuple[str, ...]
    duration: float


@dataclass(frozen=True)
class StepReport:
    """The rate of one motor program of a word's plan (step ``step``, counted from 1)."""

    step: int
    primitive: str
    motor: str
    rate: Rate

    def as_json(self) -> dict[str, object]:
        return {"step": self.step, "primitive": self.primitive, "motor": self.motor,
                **self.rate.as_json()}  # fmt: skip


@dataclass(frozen=True)
class WordReport:
    """One word over every seed: the whole word's rate, each step's, the failures counted."""

    name: str
    level: int
    plan: tuple[str, ...]
    word_rate: Rate
    steps: tuple[StepReport, ...]
    failures: dict[str, int]
    cluttered: Rate | None = None
    """The whole word's rate in the same scenes with ``clutter`` more objects (None: not run)."""
    cluttered_failures: dict[str, int] = field(default_factory=dict)

    def as_json(self) -> dict[str, object]:
        clutter = {} if self.cluttered is None else {
            "cluttered": {"achieved": self.cluttered.as_json(),
                          "failures": self.cluttered_failures},
        }  # fmt: skip
        return {
            "word": self.name,
            "level": self.level,
            "plan": list(self.plan),
            "achieved": self.word_rate.as_json(),
            "steps": [step.as_json() for step in self.steps],
            "failures": self.failures,
            **clutter,
        }


@dataclass(frozen=True)
class LevelReport:
    """The words of one level pooled: whole words, each motor program, the failures."""

    level: int
    words: tuple[str, ...]
    word_rate: Rate
    programs: dict[str, Rate]
    failures: dict[str, int]

    def as_json(self) -> dict[str, object]:
        return {
            "level": self.level,
            "words": list(self.words),
            "achieved": self.word_rate.as_json(),
            "programs": {name: rate.as_json() for name, rate in self.programs.items()},
            "failures": self.failures,
        }


@dataclass(frozen=True)
class Evaluation:
    """The report of :func:`evaluate`; ``workers``, ``wall_time`` and ``ray_start`` say how it
    ran (the rest does not depend on them)."""

    robot: str
    seeds: int
    ranges: SceneRanges
    words: tuple[WordReport, ...]
    levels: tuple[LevelReport, ...]
    episodes: tuple[dict[str, object], ...]
    workers: int
    wall_time: float
    simulated_time: float = field(default=0.0)
    clutter: int = 0
    """How many more objects each cluttered scene has (0: none were run)."""
    ray_start: float | None = None
    """s it took to start Ray and its workers before the first episode (None: ran here)."""

    def results(self) -> dict[str, object]:
        """Everything measured, independent of how many workers ran it."""
        return {
            "robot": self.robot,
            "seeds": self.seeds,
            "clutter": self.clutter,
            "scenes": self.ranges.model_dump(mode="json"),
            "words": [word.as_json() for word in self.words],
            "levels": [level.as_json() for level in self.levels],
            "episodes": list(self.episodes),
        }

    def as_json(self) -> dict[str, object]:
        start = None if self.ray_start is None else round(self.ray_start, 3)
        run = {"workers": self.workers, "wall_time": round(self.wall_time, 3),
               "simulated_time": round(self.simulated_time, 3), "ray_start": start}  # fmt: skip
        return {**self.results(), "run": run}


def evaluate(
    base: KnowledgeBase,
    words: Sequence[str] | None = None,
    robot: str = "icub",
    seeds: int = 100,
    ranges: SceneRanges | None = None,
    workers: int = 1,
    address: str | None = None,
    on_progress: Callable[[int, int], None] | None = None,
    clutter: int = 0,
) -> Evaluation:
    """Run every word of ``words`` (default: all of ``base``) with seeds 0 to ``seeds`` - 1 on
    ``robot``, each seed in the scene it draws from ``ranges``, and report the success rates.

    ``workers`` is the number of episodes run at once: 1 (the default) runs them in this
    process, without Ray; more run on as many Ray actors, each loading its robot (the report
    says how long starting them took, ``ray_start``); ``address`` names an existing Ray cluster
    to run on. ``on_progress`` gets (episodes done, episodes in all) as they finish. With
    ``clutter`` every word also runs in each seed's scene with that many more objects around
    the object (:meth:`sim.scene_ranges.SceneRanges.draw`), its rate reported beside.
    """
    from sim.robots import ROBOTS
    from sim.run import check_plan
    from sim.scene_ranges import SceneRanges

    if robot not in ROBOTS:
        ROBOTS.load(robot)  # the error that lists the known robots
    if seeds < 1:
        raise UsageError("an evaluation needs at least one seed")
    if workers < 1:
        raise UsageError("an evaluation needs at least one worker")
    ranges = ranges or SceneRanges()
    names = list(words) if words is not None else list(base.names)
    plans = {word: plan_word(base, word) for word in names}
    for plan in plans.values():
        check_plan(plan.motors)
    if clutter < 0:
        raise UsageError("--clutter counts the extra objects: 0 or more")
    scenes = [ranges.draw(seed) for seed in range(seeds)]
    try:
        crowded = [ranges.draw(seed, clutter) for seed in range(seeds)] if clutter else []
    except ValueError as error:
        raise UsageError(f"--clutter {clutter}: {error}") from None
    jobs = [
        Job(i * seeds + seed, word, seed, plans[word].motors, scenes[seed])
        for i, word in enumerate(names)
        for seed in range(seeds)
    ]
    single = len(jobs)
    jobs += [
        Job(single + i * seeds + seed, word, seed, plans[word].motors, crowded[seed])
        for i, word in enumerate(names)
        for seed in range(len(crowded))
    ]
    started = time.perf_counter()
    ray_start = None
    if workers == 1 and address is None:
        results, used = run_here(robot, ranges, jobs, on_progress), 1
    else:
        results, used, ray_start = run_on_ray(robot, ranges, jobs, workers, address, on_progress)
    wall = time.perf_counter() - started
    by_index = sorted(results, key=lambda result: result.index)
    reports = tuple(
        _word_report(base, plans[word].primitives, plans[word].motors, word,
                     by_index[i * seeds:(i + 1) * seeds],
                     by_index[single + i * seeds:single + (i + 1) * seeds] if clutter else None)
        for i, word in enumerate(names)
    )  # fmt: skip
    episodes = tuple(
        {
            "word": job.word,
            "seed": job.seed,
            **({"clutter": clutter} if job.index >= single else {}),
            "object": _described(job.scene),
            "achieved": list(result.achieved),
            "reasons": list(result.reasons),
        }
        for job, result in zip(jobs, by_index, strict=True)
    )
    return Evaluation(
        robot=robot,
        seeds=seeds,
        ranges=ranges,
        words=reports,
        levels=_level_reports(reports, by_index[:single], jobs[:single]),
        episodes=episodes,
        workers=used,
        wall_time=wall,
        ray_start=ray_start,
        simulated_time=sum(result.duration for result in results),
        clutter=clutter,
    )


def _described(scene: Scene) -> dict[str, object] | None:
    """The object acted on in ``scene``, as an episode of the report gives it."""
    spec = scene.named(None)
    if spec is None:
        return None
    return spec.model_dump(mode="json", exclude={"region", "colour", "name"}, exclude_none=True)


def _normalised(reason: str) -> str:
    """A reason with its measured numbers blanked, so that like failures count together.

    >>> _normalised("the object moved only 3.2 cm further from the robot (needs 5 cm)")
    'the object moved only # cm further from the robot (needs # cm)'
    """
    return re.sub(r"-?\d+(\.\d+)?", "#", reason)


def _failures(motors: Sequence[str], results: Sequence[Result]) -> dict[str, int]:
    reasons: Counter[str] = Counter()
    for result in results:
        for motor, achieved, reason in zip(motors, result.achieved, result.reasons, strict=True):
            if not achieved:
                reason = _normalised(reason)
                reasons[reason if reason.startswith(f"{motor}:") else f"{motor}: {reason}"] += 1
    return dict(sorted(reasons.items(), key=lambda item: (-item[1], item[0])))


def _word_report(
    base: KnowledgeBase,
    primitives: tuple[str, ...],
    motors: tuple[str, ...],
    word: str,
    results: Sequence[Result],
    cluttered: Sequence[Result] | None = None,
) -> WordReport:
    trials = len(results)
    steps = tuple(
        StepReport(k + 1, primitive, motor, Rate(sum(r.achieved[k] for r in results), trials))
        for k, (primitive, motor) in enumerate(zip(primitives, motors, strict=True))
    )
    whole = Rate(sum(all(r.achieved) for r in results), trials)
    crowded = None if cluttered is None else Rate(sum(all(r.achieved) for r in cluttered),
                                                  len(cluttered))  # fmt: skip
    return WordReport(word, base.level_of(word), primitives, whole, steps,
                      _failures(motors, results), crowded,
                      _failures(motors, cluttered or []))  # fmt: skip


def _level_reports(
    reports: Sequence[WordReport], results: Sequence[Result], jobs: Sequence[Job]
) -> tuple[LevelReport, ...]:
    levels = []
    for level in sorted({report.level for report in reports}):
        members = [report for report in reports if report.level == level]
        chosen = {report.name for report in members}
        pairs = [(job, result) for job, result in zip(jobs, results, strict=True)
                 if job.word in chosen]  # fmt: skip
        programs: dict[str, list[int]] = {}
        failures: Counter[str] = Counter()
        for job, result in pairs:
            for motor, achieved in zip(job.motors, result.achieved, strict=True):
                tally = programs.setdefault(motor, [0, 0])
                tally[0] += achieved
                tally[1] += 1
            failures.update(_failures(job.motors, [result]))
        levels.append(
            LevelReport(
                level,
                tuple(report.name for report in members),
                Rate(
                    sum(r.word_rate.successes for r in members),
                    sum(r.word_rate.trials for r in members),
                ),
                {name: Rate(*tally) for name, tally in programs.items()},
                dict(sorted(failures.items(), key=lambda item: (-item[1], item[0]))),
            )
        )
    return tuple(levels)


def run_jobs(simulator: object, jobs: Sequence[Job]) -> list[Result]:
    """Run ``jobs`` one after another on a loaded :class:`sim.Simulator`."""
    results = []
    for job in jobs:
        episode = simulator.run(job.motors, seed=job.seed, scene=job.scene)  # type: ignore[attr-defined]
        results.append(
            Result(
                job.index,
                tuple(action.achieved for action in episode.actions),
                tuple(action.reason for action in episode.actions),
                episode.duration,
            )
        )
    return results


def _chunks(jobs: Sequence[Job]) -> list[list[Job]]:
    return [list(jobs[k : k + CHUNK]) for k in range(0, len(jobs), CHUNK)]


def run_here(
    robot: str,
    ranges: SceneRanges,
    jobs: Sequence[Job],
    on_progress: Callable[[int, int], None] | None = None,
) -> list[Result]:
    """Run every job in this process, on one robot loaded once."""
    from sim.run import Simulator

    results: list[Result] = []
    with Simulator(robot, ranges.draw(0)) as simulator:
        for chunk in _chunks(jobs):
            results += run_jobs(simulator, chunk)
            if on_progress is not None:
                on_progress(len(results), len(jobs))
    return results


class _Worker:
    """A Ray actor: one robot loaded for every episode it is given."""

    def __init__(self, robot: str, scene: Scene) -> None:
        from sim.run import Simulator

        self.simulator = Simulator(robot, scene)

    def ready(self) -> bool:
        """True once the robot is loaded (the actor's start is over)."""
        return True

    def run(self, jobs: list[Job]) -> list[Result]:
        return run_jobs(self.simulator, jobs)


def run_on_ray(
    robot: str,
    ranges: SceneRanges,
    jobs: Sequence[Job],
    workers: int,
    address: str | None,
    on_progress: Callable[[int, int], None] | None = None,
) -> tuple[list[Result], int, float]:
    """Run the jobs on ``workers`` Ray actors; the results, how many workers ran them, and
    the seconds it took to start Ray (unless it ran already) and the actors, each loading its
    robot, before the first episode."""
    try:
        import ray
        from ray.util import ActorPool
    except ImportError:
        raise MissingPackageError(
            "ray", "running episodes on several workers", extra="cluster"
        ) from None
    starting = time.perf_counter()
    started_here = not ray.is_initialized()
    if started_here:
        options: dict[str, object] = {"log_to_driver": False, "logging_level": "ERROR"}
        if address is None:  # a local Ray of our own: no dashboard, as many CPUs as workers
            options.update(include_dashboard=False, num_cpus=workers)
        ray.init(address=address, **options)
    try:
        actor = ray.remote(num_cpus=1)(_Worker)
        scene = ranges.draw(0)
        actors = [actor.remote(robot, scene) for _ in range(workers)]
        ray.get([worker.ready.remote() for worker in actors])
        start = time.perf_counter() - starting
        pool = ActorPool(actors)
        results: list[Result] = []
        for done in pool.map_unordered(lambda a, chunk: a.run.remote(chunk), _chunks(jobs)):
            results += done
            if on_progress is not None:
                on_progress(len(results), len(jobs))
        return results, workers, start
    finally:
        if started_here:
            ray.shutdown()


def markdown(evaluation: Evaluation) -> str:
    """The report as Markdown: a table of words, one of levels, the failures counted."""
    lines = [
        f"# Success rates on {evaluation.robot}: {len(evaluation.words)} words"
        f" x {evaluation.seeds} seeds",
        "",
        "Rates with their 95 % Wilson interval (in brackets); every seed its own randomised scene.",
        "",
    ]
    crowded = evaluation.clutter
    if crowded:
        lines.insert(
            -1,
            f"Beside each word's rate, its rate in the same scenes with "
            f"{counted(crowded, 'more object', 'more objects')} around the object (--clutter), "
            "judged on them too.",
        )
    extra = f" with {counted(crowded, 'more object', 'more objects')} |" if crowded else ""
    lines += [
        f"| word | level | plan | word achieved |{extra} each motor program |",
        "| --- " * (5 + bool(crowded)) + "|",
    ]
    for word in evaluation.words:
        steps = "; ".join(f"{step.motor} {step.rate.short()}" for step in word.steps)
        beside = f" {word.cluttered} |" if word.cluttered is not None else ""
        lines.append(
            f"| {word.name} | {word.level} | {' '.join(word.plan)} | {word.word_rate} |{beside}"
            f" {steps} |"
        )
    lines += [
        "",
        "| level | words | words achieved | motor programs |",
        "| --- | --- | --- | --- |",
    ]
    for level in evaluation.levels:
        programs = "; ".join(f"{name} {rate.short()}" for name, rate in level.programs.items())
        lines.append(
            f"| {level.level} | {' '.join(level.words)} | {level.word_rate} | {programs} |"
        )
    lines += _failures_section(
        "## Failures", "every episode", [(word.name, word.failures) for word in evaluation.words]
    )
    if crowded:
        lines += _failures_section(
            f"## Failures with {counted(crowded, 'more object', 'more objects')}",
            "every cluttered episode",
            [(word.name, word.cluttered_failures) for word in evaluation.words],
        )
    return "\n".join(lines) + "\n"


def _failures_section(
    heading: str, episodes: str, failures: Sequence[tuple[str, dict[str, int]]]
) -> list[str]:
    """A report section listing each word's failure reasons with their counts."""
    lines = ["", heading, ""]
    listed = [(name, reason, count) for name, reasons in failures
              for reason, count in reasons.items()]  # fmt: skip
    if not listed:
        lines.append(f"None: every outcome was achieved in {episodes}.")
    lines += [f"- {name}: {reason} ({count}x)" for name, reason, count in listed]
    return lines
