"""Descriptions: ``A and B and C`` or ``[A, B, C]``, split into word names with their positions."""

from __future__ import annotations

import re

from groundwork.yamlread import Node, Refused, Scalar, Seq, shape
from kb.model import NAME_RE, Position

CONNECTIVE = "and"

_TOKEN = re.compile(r"\S+")
_PLAIN_DESCRIPTION = re.compile(r"[A-Z][A-Z0-9_]*(?: and [A-Z][A-Z0-9_]*)*")
_QUOTES = frozenset("'\"")


class DescriptionReader:
    """The description half of the lexicon walker (``kb.source``): it needs the walker's
    ``file`` and ``report``."""

    file: str
    max_words: int
    too_long: int
    """``3 * max_words`` characters: a shorter description cannot hold too many words."""

    def report(self, code: str, node: Node | Position, message: str, hint: str = "") -> None:
        raise NotImplementedError

    def description(
        self, key_node: Scalar, node: Node
    ) -> tuple[tuple[str, ...], tuple[int, ...], tuple[int, ...]] | None:
        """The words of a description, their lines and their columns; None after saying why not."""
        owner = key_node.value
        if type(node) is Scalar:  # the common case first, fast (one attribute read each)
            value = node.value
            if len(value) >= self.too_long and value.count(CONNECTIVE) >= self.max_words:
                self.report(  # each connective takes 3 characters: only a long text has too many
                    "E014",
                    node,
                    f"the description of {owner} has more than the {self.max_words:,} words a "
                    "description may hold",
                    "describe it by fewer words, or raise the limit: kb validate --max-words N",
                )
                return None
            line = node.line
            if line == node.end_line and _PLAIN_DESCRIPTION.fullmatch(value):
                # every word is a name: positions by arithmetic
                words = value.split(" and ")
                column = node.column + (1 if node.style in _QUOTES else 0)
                columns = []
                for word in words:
                    columns.append(column)
                    column += len(word) + 5
                return tuple(words), (line,) * len(words), tuple(columns)
        if isinstance(node, Scalar):
            if node.is_null or not node.value.strip():
                return self.empty_description(owner, key_node if node.is_null else node)
            tokens = self.split_description(owner, node)
        elif isinstance(node, Seq):
            if not node.items:
                return self.empty_description(owner, node)
            tokens = []
            for item in node.items:
                if isinstance(item, Refused):
                    return None
                if not isinstance(item, Scalar):
                    self.report(
                        "E002",
                        item,
                        f"an item of {owner}'s description must be a word, not {shape(item)}",
                    )
                    return None
                tokens.append((item.value, (item.line, item.column)))
        else:
            self.report(
                "E002",
                node,
                f"the description of {owner} must be 'A and B' or a list, not {shape(node)}",
                "write KEEP: GRASP and STOP, or KEEP: [GRASP, STOP]",
            )
            return None
        if tokens is None:
            return None
        ok = True
        for token, (line, column) in tokens:
            if NAME_RE.fullmatch(token):
                continue
            ok = False
            hint = "give one word per list item" if " " in token.strip() else name_hint(token)
            self.report(
                "E011",
                Position(file=self.file, line=line, column=column),
                f"{token!r} in the description of {owner} is not a word name",
                hint,
            )
        if not ok:
            return None
        words = tuple(token for token, _ in tokens)
        return words, tuple(at[0] for _, at in tokens), tuple(at[1] for _, at in tokens)

    def empty_description(self, owner: str, node: Node) -> None:
        self.report(
            "E010",
            node,
            f"the description of {owner} is empty",
            "say what it is made of, e.g. GRASP and STOP, or move it to primitives:",
        )

    def split_description(
        self, owner: str, node: Scalar
    ) -> list[tuple[str, tuple[int, int]]] | None:
        """Split ``A and B and C`` into words with their positions.

        Positions are exact for a one-line plain or quoted scalar; for a scalar spread over
        several lines every word gets the scalar's own position.
        """
        single_line = node.line == node.end_line
        offset = 1 if node.style in ('"', "'") else 0
        tokens = []
        for index, match in enumerate(_TOKEN.finditer(node.value)):
            token = match.group()
            column = node.column + (offset + match.start() if single_line else 0)
            where = (node.line, column)
            expect_word = index % 2 == 0
            if expect_word and token == CONNECTIVE:
                return self.bad_description(owner, where, "expected a word, found 'and'")
            if not expect_word and token != CONNECTIVE:
                previous = tokens[-1][0]
                return self.bad_description(
                    owner, where, f"expected 'and' between {previous!r} and {token!r}"
                )
            if expect_word:
                if index == 0 and token.lower() == "is":
                    return self.bad_description(
                        owner,
                        where,
                        "a description does not start with 'is'",
                        "leave out 'is': write KEEP: GRASP and STOP",
                    )
                if token.endswith(","):
                    return self.bad_description(owner, where, f"{token!r} ends in a comma")
                tokens.append((token, where))
        if node.value.split()[-1] == CONNECTIVE:
            # a block scalar ends on the next entry's line: it is reported where it starts
            block = node.style in ("|", ">")
            end = (node.line, node.column) if block else (node.end_line, node.end_column)
            return self.bad_description(owner, end, "the description ends in 'and'")
        return tokens

    def bad_description(
        self,
        owner: str,
        where: tuple[int, int],
        problem: str,
        hint: str = "write the words separated by ' and ' (GRASP and STOP), or as a list",
    ) -> None:
        position = Position(file=self.file, line=where[0], column=where[1])
        self.report("E013", position, f"in the description of {owner}: {problem}", hint)


def name_hint(text: str) -> str:
    """What a word name looks like, and the name ``text`` was probably meant to be.

    >>> name_hint("move-arm").split(": ")[-1]
    "did you mean 'MOVE_ARM'?"
    """
    hint = "word names are upper-case letters, digits and '_', starting with a letter"
    if text.strip() != text and NAME_RE.fullmatch(text.strip()):
        return (
            "a name holds no spaces or line breaks (a '|' key keeps its newline): "
            f"did you mean {text.strip()!r}?"
        )
    upper = re.sub(r"[^A-Z0-9_]", "_", text.upper())
    return f"{hint}: did you mean {upper!r}?" if NAME_RE.fullmatch(upper) else hint
