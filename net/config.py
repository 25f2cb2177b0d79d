"""Every hyper-parameter of the network and its training, in one pydantic model.

The defaults are the paper's where it gives them (Sections III.B and IV.A, Table I). Where it
is silent (whether earlier words are presented again, how a description's outputs become a
target, bias units, what the RMSE averages over, what an iteration is, the readout), each
choice is a named option, so a reading of the paper is a config (``net.readings``); the
defaults are one reading: no re-presentation, union targets. A YAML file sets any of them
(``hidden: 12``, ``rehearse: true``); the command line overrides the file.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from groundwork.yamlmodel import to_python, validate_model
from groundwork.yamlread import Kind, Problem, YamlError, read, shape
from net.errors import ConfigError

Presentation = Literal["shuffled", "cyclic"]
Combine = Literal["max", "mean", "sum-clipped", "readout", "steps"]
Rmse = Literal["units", "words"]
Iteration = Literal["presentation", "sweep"]

MAX_ITERATIONS = 10_000_000
"""The most iterations a level may take (333 times the paper's 30,000): bounded before any
work, since each one is held in memory (the order of presentation)."""
MAX_CURVE_POINTS = 100_000
"""The most points an RMSE curve may have (``iterations / record_every``), for the same
reason."""


class _RaisingConfigError(type(BaseModel)):  # type: ignore[misc]
    """``TrainingConfig(...)`` with settings out of range raises a ``ConfigError`` (exit 2), as
    a file or an option does; validating (``model_validate``, a model holding a config) keeps
    pydantic's error, which the strict reader places on a file's lines."""

    def __call__(cls, *args: Any, **kwargs: Any) -> Any:
        try:
            return super().__call__(*args, **kwargs)
        except ValidationError as error:
            raise _config_error(error) from None


class TrainingConfig(BaseModel, metaclass=_RaisingConfigError):
    """The network, the online backpropagation that trains it, and the grounding transfer.

    >>> config = TrainingConfig(rehearse=True)
    >>> (config.hidden, config.learning_rate, config.momentum, config.iterations, config.rehearse)
    (8, 0.2, 0.9, 30000, True)
    """

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    model: str = Field(
        "mlp",
        description="the architecture: 'mlp' (the 2011 network, a set of primitives per word), "
        "'recurrent' (a Jordan network, a sequence of primitives per word) or 'dictionary' (an "
        "embedding per word, for a dictionary's vocabulary)",
    )
    hidden: int = Field(8, ge=1, le=10_000, description="hidden sigmoid units (at most 10,000)")
    slope: float = Field(1.0, gt=0, le=100, description="slope (lambda) of every sigmoid")
    init_range: float = Field(
        0.5,
        ge=0,
        le=100,
        description="weights and biases start uniform in [-init_range, init_range]",
    )
    learning_rate: float = Field(0.2, gt=0, le=100, description="learning rate (alpha)")
    momentum: float = Field(0.9, ge=0, lt=1, description="momentum (beta)")
    iterations: int = Field(
        30_000,
        ge=1,
        le=MAX_ITERATIONS,
        description="iterations per level (see 'iteration'; at most 10,000,000)",
    )
    iteration: Iteration = Field(
        "presentation",
        description="what one iteration is: 'presentation' (one pattern, one update) or "
        "'sweep' (every pattern of the level once)",
    )
    presentation: Presentation = Field(
        "shuffled",
        description="order of the patterns: 'shuffled' (every sweep a new random order, per "
        "seed) or 'cyclic' (declaration order, over and over)",
    )
    combine: Combine = Field(
        "max",
        description="how the outputs of a description's words make the target: 'max' (the "
        "union of their primitives), 'mean', 'sum-clipped' (sum, clipped to 1), 'readout' (the "
        "union of their readouts: 1 where some description word's output is above the "
        "threshold, else 0), or 'steps' "
        "(no combining: each description word's output is a pattern of its own, trained in "
        "turn, 'one step for each basic action primitive')",
    )
    rehearse: bool = Field(
        False,
        description="present every earlier level's patterns again, with the targets they were "
        "learned on, interleaved with each level's own (the paper does not say)",
    )
    bias: bool = Field(True, description="bias units on the hidden and output layers")
    rmse: Rmse = Field(
        "units",
        description="what the RMSE averages over: 'units' (the mean over patterns and output "
        "units) or 'words' (over patterns of each pattern's summed squared error, sqrt(outputs) "
        "times 'units')",
    )
    threshold: float = Field(
        0.5,
        gt=0,
        lt=1,
        description="readout: an output unit above this is an active primitive (0.25 counts a "
        "half-on unit, what 'steps' makes of a unit one of two description words has, as on)",
    )
    memory: float = Field(
        0.5,
        ge=0,
        lt=1,
        description="how much of what they held the recurrent network's state units keep at "
        "each step (s_t = memory s_(t-1) + the last primitive, Jordan 1986)",
    )
    max_length: int = Field(
        16,
        ge=1,
        description="the longest sequence of primitives a word may have (recurrent model)",
    )
    epochs: int = Field(
        12,
        ge=1,
        le=10_000,
        description="dictionary model: passes over a higher level's words, in minibatches",
    )
    grounding_epochs: int = Field(
        40, ge=1, le=10_000, description="dictionary model: passes over the primitives (BG)"
    )
    levels: int = Field(
        0,
        ge=0,
        description="dictionary model: train only the curriculum's first this many levels (BG "
        "is the first; 0: all): a deep dictionary's shallow part, in minutes",
    )
    batch_size: int = Field(
        256, ge=1, le=100_000, description="dictionary model: a level's words a minibatch"
    )
    replay: int = Field(
        10_000,
        ge=0,
        le=10_000_000,
        description="dictionary model with rehearse: earlier patterns kept for rehearsal (a "
        "seeded reservoir sample); each minibatch adds as many of them as it has new words",
    )
    forgetting_every: int = Field(
        0,
        ge=0,
        description="dictionary model: levels between two measurements of every earlier "
        "level's fidelity (the forgetting curve; 0: about 10 over the run)",
    )
    record_every: int = Field(
        100,
        ge=1,
        le=MAX_ITERATIONS,
        description="iterations between two points of the RMSE curves (at most 10,000,000)",
    )

    @model_validator(mode="after")
    def _bounded_curves(self) -> TrainingConfig:
        points = self.iterations // self.record_every + 1
        if points > MAX_CURVE_POINTS:
            least = -(-self.iterations // (MAX_CURVE_POINTS - 1))
            raise ValueError(
                f"{self.iterations:,} iterations recorded every {self.record_every:,} make "
                f"{points:,} points of each RMSE curve, more than the {MAX_CURVE_POINTS:,} "
                f"allowed; raise record_every to {least:,} or more"
            )
        return self

    @model_validator(mode="before")
    @classmethod
    def _architecture_defaults(cls, data: Any) -> Any:
        """An architecture's own defaults (``Architecture.defaults``) for the settings not given:
        ``TrainingConfig(model="recurrent").hidden`` is the recurrent network's 16."""
        if not isinstance(data, dict) or data.get("model", "mlp") == "mlp":
            return data
        from net.architecture import ARCHITECTURES

        if data["model"] not in ARCHITECTURES:
            return data  # the field's validator says so
        return ARCHITECTURES.load(data["model"]).defaults | data

    @field_validator("model")
    @classmethod
    def _registered(cls, name: str) -> str:
        from net.architecture import ARCHITECTURES

        if name not in ARCHITECTURES:
            known = ", ".join(ARCHITECTURES.names())
            raise ValueError(f"unknown architecture {name!r}; known: {known}")
        return name


def load_config(
    path: Path | None = None, overrides: Mapping[str, object] | None = None
) -> TrainingConfig:
    """The config in a YAML file (the paper's defaults if ``path`` is None), then ``overrides``.

    The file is read by the strict reader (``groundwork.yamlread``): a repeated key, a tag, an
    unknown key (with a did-you-mean) or a bad value is a ``YamlError`` listing every problem
    with its line and column; a bad override is a ``ConfigError``. Every number is finite.

    >>> load_config(overrides={"hidden": 12}).hidden
    12
    """
    data: object = {}
    root = None
    problems: list[Problem] = []
    if path is not None:
        root, problems = read(path)
        data = to_python(root, problems) if root is not None else {}
        if not isinstance(data, dict):
            known = ", ".join(TrainingConfig.model_fields)
            problem = f"a config is a mapping of keys to values, not {shape(root)}"
            hint = f"for example 'hidden: 8'; known keys: {known}"
            raise YamlError(
                path, [*problems, Problem(Kind.TYPE, root.line, root.column, problem, hint)]
            )
    overrides = dict(overrides or {})
    from_file = {key: value for key, value in data.items() if key not in overrides}
    validate_model(path or "settings", root, from_file, TrainingConfig, problems)
    try:
        return TrainingConfig.model_validate({**from_file, **overrides})
    except ValidationError as error:
        raise _config_error(error) from None


def _config_error(error: ValidationError) -> ConfigError:
    first = error.errors()[0]
    key = str(first["loc"][0]) if first["loc"] else ""
    message = first["msg"].removeprefix("Value error, ")
    if not key:
        return ConfigError("settings", message)
    return ConfigError("settings", f"{key}: {message}", f"{key} is the {_meaning(key)}")


def _meaning(key: str) -> str:
    field = TrainingConfig.model_fields.get(key)
    return field.description if field and field.description else "setting"
