"""The trained recurrent network as users see it: a torch module from a word to a sequence of
primitives."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

from net.config import TrainingConfig
from net.model import LocalistWords

END = "END"
"""The name of the output unit that closes a sequence."""


class RecurrentNet(LocalistWords, nn.Module):
    """A Jordan network: a localist input unit per word (held over the steps), a sigmoid hidden
    layer that also sees the state units (``state``), and a sigmoid output per primitive plus
    END. The state units hold what was fed back so far: s_0 = 0, s_t = memory s_{t-1} +
    f_{t-1}, with f the network's own outputs (or, in training, the targets). Step k's highest
    output is the k-th primitive; END closes the sequence.

    The parameters start at zero; ``load_checkpoint`` or ``TrainingRun.network`` give trained
    ones. ``input``, ``state`` and ``output`` are plain ``nn.Linear`` layers, float64.

    >>> net = RecurrentNet(["GRASP", "STOP", "KEEP"], ["GRASP", "STOP"])
    >>> net.outputs  # the output units
    ('GRASP', 'STOP', 'END')
    >>> net(net.encode(["KEEP"]), steps=2).shape  # (words, steps, outputs)
    torch.Size([1, 2, 3])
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
        self.config = config or TrainingConfig(model="recurrent")
        self.words = tuple(words)
        """The input units: every word of the lexicon in declaration order."""
        self.primitives = tuple(primitives)
        self.outputs = (*self.primitives, END)
        """The output units: the primitives in declaration order, then END."""
        self.seed = seed
        self.lexicon_hash = lexicon_hash
        self._index = {word: i for i, word in enumerate(self.words)}
        hidden = self.config.hidden
        self.input = nn.Linear(len(self.words), hidden, dtype=dtype)
        self.state = nn.Linear(len(self.outputs), hidden, bias=False, dtype=dtype)
        self.output = nn.Linear(hidden, len(self.outputs), dtype=dtype)
        for parameter in self.parameters():
            nn.init.zeros_(parameter)

    @property
    def input_layer(self) -> nn.Linear:
        return self.input

    def forward(
        self, inputs: torch.Tensor, steps: int, fed: torch.Tensor | None = None
    ) -> torch.Tensor:
        """Outputs (..., steps, outputs) for input vectors (..., words) held over ``steps``,
        the state units fed the network's own outputs, or ``fed`` (..., steps, outputs) (the
        targets, as in training)."""
        slope, memory = self.config.slope, self.config.memory
        held = self.input(inputs)
        outputs: list[torch.Tensor] = []
        state = held  # a placeholder, not used at t = 0
        for t in range(steps):
            total = held
            if t > 0:
                last = outputs[-1] if fed is None else fed[..., t - 1, :]
                state = memory * state + last if t > 1 else last
                total = held + self.state(state)
            outputs.append(torch.sigmoid(slope * self.output(torch.sigmoid(slope * total))))
        return torch.stack(outputs, dim=-2)

    @torch.no_grad()
    def steps(self, word: str) -> list[dict[str, float]]:
        """The outputs at each step for ``word``, up to and including the step whose highest
        unit is END (at most ``config.max_length + 1`` steps)."""
        outputs = self(self.encode([word]), self.config.max_length + 1)[0]
        steps = []
        for values in outputs.tolist():
            steps.append(dict(zip(self.outputs, values, strict=True)))
            if max(range(len(values)), key=values.__getitem__) == len(values) - 1:
                break
        return steps

    def generate(self, word: str) -> tuple[str, ...]:
        """The primitives the network produces for ``word``, in order (END not included)."""
        named = [max(step, key=step.__getitem__) for step in self.steps(word)]
        return tuple(name for name in named if name != END)
