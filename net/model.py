"""The trained network as users see it: a torch module from words to primitive activations."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

from groundwork.suggest import closest
from kb.errors import UnknownWordError
from net.config import TrainingConfig


class LocalistWords:
    """The word inputs both architectures share: one input unit per word of the lexicon.

    A class using it sets ``words`` and ``_index`` and names its first layer ``input_layer``.
    """

    words: tuple[str, ...]
    _index: dict[str, int]

    @property
    def input_layer(self) -> nn.Linear:
        raise NotImplementedError

    def encode(self, words: Sequence[str]) -> torch.Tensor:
        """The localist inputs of ``words``: one row each, a single 1 at the word's unit."""
        weight = self.input_layer.weight
        rows = torch.zeros(len(words), len(self.words), dtype=weight.dtype)
        for row, word in enumerate(words):
            rows[row, self.unit(word)] = 1.0
        return rows.to(weight.device)

    def unit(self, word: str) -> int:
        """The input unit of ``word``; raises ``UnknownWordError`` with a suggestion."""
        try:
            return self._index[word]
        except KeyError:
            guess = closest(word, self.words)
            raise UnknownWordError(word, (guess,) if guess else ()) from None


class GroundedNet(LocalistWords, nn.Module):
    """The paper's network (Fig. 1): a localist input unit per word, in declaration order, one
    sigmoid hidden layer, and a sigmoid output unit per primitive.

    The parameters start at zero; ``load_checkpoint`` or ``TrainingRun.network`` give trained
    ones. ``hidden`` and ``output`` are plain ``nn.Linear`` layers, float64 by default, so the
    module can be inspected, extended, converted (``.float()``) or moved (``.to("cuda")``).

    >>> net = GroundedNet(["GRASP", "STOP", "KEEP"], ["GRASP", "STOP"])
    >>> net.activate("KEEP")  # all weights zero: every sigmoid at 1/2
    {'GRASP': 0.5, 'STOP': 0.5}
    >>> net.active_primitives("KEEP")
    ()
    """

    def __init__(
        self,
        words: Sequence[str],
        primitives: Sequence[str],
        config: TrainingConfig | None = None,
        *,
        seed: int | None = None,
        lexicon_hash: str | None = None,
        dtype: torch.dtype = torch.float64,
    ) -> None:
        super().__init__()
        self.config = config or TrainingConfig()
        self.words = tuple(words)
        """The input units: every word of the lexicon in declaration order."""
        self.primitives = tuple(primitives)
        """The output units: the primitives in declaration order."""
        self.seed = seed
        """The seed it was trained with, if it was."""
        self.lexicon_hash = lexicon_hash
        """``content_hash`` of the lexicon it was trained on, if it was."""
        self._index = {word: i for i, word in enumerate(self.words)}
        self.hidden = nn.Linear(len(self.words), self.config.hidden, dtype=dtype)
        self.output = nn.Linear(self.config.hidden, len(self.primitives), dtype=dtype)
        for parameter in self.parameters():
            nn.init.zeros_(parameter)

    @property
    def input_layer(self) -> nn.Linear:
        return self.hidden

    def forward(self, inputs: torch.Tensor) -> torch.Tensor:
        """Output activations for input vectors of shape (..., words)."""
        slope = self.config.slope
        return torch.sigmoid(slope * self.output(torch.sigmoid(slope * self.hidden(inputs))))

    @torch.no_grad()
    def activate(self, word: str) -> dict[str, float]:
        """The activation of every output unit for ``word``, primitives in output order."""
        values = self(self.encode([word]))[0].tolist()
        return dict(zip(self.primitives, values, strict=True))

    def generate(self, word: str) -> tuple[str, ...]:
        """What the robot runs for ``word``: its active primitives, in output order (the 2011
        network has no order of its own)."""
        return self.active_primitives(word)

    def steps(self, word: str) -> list[dict[str, float]]:
        """The outputs for ``word``: one step, all primitives at once."""
        return [self.activate(word)]

    def active_primitives(self, word: str) -> tuple[str, ...]:
        """The primitives whose output is above the readout threshold (``config.threshold``), in
        output order."""
        threshold = self.config.threshold
        return tuple(name for name, value in self.activate(word).items() if value > threshold)
