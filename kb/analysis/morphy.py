"""WordNet's morphy: an inflected form back to its lemma, with WordNet's own exception lists and
detachment (suffix) rules, as the WordNet 3.0 library's ``morphstr`` applies them."""

from __future__ import annotations

from collections.abc import Mapping, Set
from dataclasses import dataclass

PARTS_OF_SPEECH = ("noun", "verb", "adj", "adv")
"""WordNet's four parts of speech, in the order morphy tries them (and its files are named)."""

DETACHMENT_RULES: dict[str, tuple[tuple[str, str], ...]] = {
    "noun": (
        ("s", ""),
        ("ses", "s"),
        ("xes", "x"),
        ("zes", "z"),
        ("ches", "ch"),
        ("shes", "sh"),
        ("men", "man"),
        ("ies", "y"),
    ),
    "verb": (
        ("s", ""),
        ("ies", "y"),
        ("es", "e"),
        ("es", ""),
        ("ed", "e"),
        ("ed", ""),
        ("ing", "e"),
        ("ing", ""),
    ),
    "adj": (("er", ""), ("est", ""), ("er", "e"), ("est", "e")),
    "adv": (),
}
"""WordNet 3.0's suffix rules (``morph.c``): an ending and what replaces it, per part of speech."""


@dataclass(frozen=True)
class Morphy:
    """The lemmas of each part of speech and the exception lists (``noun.exc`` …).

    >>> morphy = Morphy(
    ...     lemmas={"noun": {"dog", "church"}, "verb": {"bark", "see"}, "adj": set(), "adv": set()},
    ...     exceptions={"verb": {"saw": ("see",)}},
    ... )
    >>> [morphy.lemma(form) for form in ("dogs", "churches", "barked", "saw", "sawing", "cats")]
    ['dog', 'church', 'bark', 'see', None, None]
    """

    lemmas: Mapping[str, Set[str]]
    exceptions: Mapping[str, Mapping[str, tuple[str, ...]]]

    def lemma(self, form: str) -> str | None:
        """The first analysis of the first part of speech that has one (noun, verb, adjective,
        adverb), as NLTK's ``wordnet.morphy(form)``; None if WordNet has no lemma for it."""
        for pos in PARTS_OF_SPEECH:
            found = self.analyses(form, pos)
            if found:
                return found[0]
        return None

    def analyses(self, form: str, pos: str) -> tuple[str, ...]:
        """The lemmas of ``pos`` that ``form`` can be: the form itself first if it is one, then
        its exception-list base forms, or else what the suffix rules give."""
        return tuple(
            base for base in (form, *self.base_forms(form, pos)) if base in self.lemmas[pos]
        )

    def base_forms(self, form: str, pos: str) -> tuple[str, ...]:
        """The lemmas of ``pos`` other than ``form`` that it can be an inflection of."""
        known = self.lemmas[pos]
        listed = self.exceptions.get(pos, {}).get(form)
        if listed:
            return tuple(dict.fromkeys(b for b in listed if b != form and b in known))
        # morph.c leaves nouns in -ss and words of two letters or fewer to the exception list.
        if pos == "noun" and (form.endswith("ss") or len(form) <= 2):
            return ()
        found = (
            form[: len(form) - len(ending)] + replacement
            for ending, replacement in DETACHMENT_RULES[pos]
            if form.endswith(ending)
        )
        return tuple(dict.fromkeys(base for base in found if base != form and base in known))
