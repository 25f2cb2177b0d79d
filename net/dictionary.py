"""The dictionary architecture: grounding transfer at the scale of a dictionary (issue 25).

The 2011 network, made for a vocabulary of 143,684 words and 2,735 primitives: the localist
input is an embedding (one row of ``hidden`` weights a word: what a one-hot input times the
first layer is), one sigmoid hidden layer (``hidden``, 128 by default), one sigmoid output per
primitive. It is trained in torch, float32, by minibatches: each level for ``epochs`` passes
(``grounding_epochs`` for the primitives) over its words in minibatches of ``batch_size``, by
Adam (``learning_rate``, β1 = ``momentum``) on the binary cross-entropy of its outputs, the
optimiser starting from rest at each level, and with ``rehearse`` every minibatch of the
level's words joined by as many earlier patterns drawn from a replay memory (a seeded
reservoir sample of ``replay`` earlier patterns, with the targets they were learned on).

Grounding transfer is the paper's: a word's target is made from the network's own outputs for
its description words (learning off), combined as ``combine`` says; the symbolic expansion
(``kb``'s primitive sets) only judges (``net.scale_measures``). It trains through the loop every
architecture shares (``net.curriculum.through_levels``), to which ``net.scale.DictionaryLevels``
supplies its targets, its minibatches and its judging (and a control); this module is the
architecture and the torch module a user holds.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, ClassVar

from kb.knowledge import KnowledgeBase, Level
from net.architecture import Architecture, Batch, LevelTargets
from net.config import TrainingConfig
from net.errors import ConfigError

if TYPE_CHECKING:
    from net.dictionary_model import DictionaryNet


class Dictionary(Architecture):
    """An embedding per word, one sigmoid hidden layer, a sigmoid output per primitive, trained
    by minibatches (``net.scale``)."""

    name = "dictionary"
    version = 1
    defaults: ClassVar[dict[str, object]] = {
        "hidden": 128,
        "learning_rate": 0.05,
        "rehearse": True,
    }
    """A hidden layer of 128 (2,735 outputs an update are the cost) and a learning rate that
    grounds the primitives in 40 passes; rehearsal, since without it every level retrains the
    shared output layer on its own words alone (docs/dictionary.md)."""
    batch_sizes: ClassVar[tuple[int, ...]] = ()
    """No compiled kernels: torch."""

    def check(self, base: KnowledgeBase, config: TrainingConfig) -> None:
        """Any lexicon fits; the recurrent network's ``combine: steps`` does not apply."""
        if config.combine == "steps":
            raise ConfigError(
                "settings",
                "combine: 'steps' trains one pattern per description word, a reading of the "
                "paper's 14-word network; the dictionary network combines a description's outputs",
                "choose combine max, mean, sum-clipped or readout",
            )

    def initialise(
        self, seeds: Sequence[int], base: KnowledgeBase, config: TrainingConfig
    ) -> Batch:
        raise self._not_curriculum()

    def patterns(self, base: KnowledgeBase, level: Level, batch: Batch) -> LevelTargets:
        raise self._not_curriculum()

    @staticmethod
    def _not_curriculum() -> ConfigError:
        return ConfigError(
            "settings",
            "model 'dictionary' trains with its control and its own report (net.scale.train, "
            "through net.curriculum's loop), not as a batch of seeds (net.train)",
            "call net.scale.train, or kb train --model dictionary",
        )

    def module(
        self,
        words: Sequence[str],
        primitives: Sequence[str],
        config: TrainingConfig,
        *,
        seed: int | None = None,
        lexicon_hash: str | None = None,
    ) -> DictionaryNet:
        from net.dictionary_model import DictionaryNet

        return DictionaryNet(words, primitives, config, seed=seed, lexicon_hash=lexicon_hash)
