"""The object catalogue: the objects the robot may be shown, their properties and how much they
are liked (the paper's Section III.A), read and validated like a lexicon.

A catalogue file::

    name: objects
    description: what the labels mean (the rule a person can read)
    decisions: {accept: ACCEPT, reject: REJECT}   # optional: the words the decision runs
    held_out: [RED_BALL, ...]                      # never trained on; judged after training
    objects:
      RED_BALL: {shape: sphere, size: 0.06, mass: 0.12, colour: [0.85, 0.1, 0.1],
                 friction: 0.8, likeness: 0.9}

``size`` is the edge of a cube, the diameter of a sphere, the diameter and height of a
cylinder (m); ``mass`` in kg; ``colour`` RGB in [0, 1]; ``friction`` optional (0.8);
``likeness`` in [0, 1], the label (optional for objects that are only to be judged).
Every problem is reported in one run with its file, line and column (codes ``E2xx``).

>>> catalogue = load_catalogue()
>>> catalogue.decisions, len(catalogue.objects) >= 30
(('ACCEPT', 'REJECT'), True)
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict

from groundwork.suggest import closest
from kb.diagnostics import Diagnostic, Note
from kb.errors import KbError
from kb.model import NAME_RE, Position

DEFAULT_CATALOGUE = Path(__file__).resolve().parent.parent / "lexicon" / "objects.yaml"
"""The shipped catalogue (``lexicon/objects.yaml``)."""

CODES: dict[str, str] = {
    "E201": "the file cannot be read",
    "E202": "the file is not valid YAML",
    "E203": "a value has the wrong type",
    "E204": "unknown key",
    "E205": "a value is out of range",
    "E206": "an object is defined twice",
    "E207": "a key is given twice",
    "E208": "a required key is missing",
    "E209": "held_out names an object that is not in the catalogue",
    "E210": "a name is not an object name",
    "E211": "the catalogue has no objects",
    "W201": "an object has no likeness label",
}
"""Every catalogue diagnostic code and what it means."""

TOP_KEYS = ("name", "description", "decisions", "held_out", "objects")
OBJECT_KEYS = ("shape", "size", "mass", "colour", "friction", "likeness")
DECISION_KEYS = ("accept", "reject")
SHAPES = ("cube", "sphere", "cylinder")
RANGES: dict[str, tuple[float, float, bool]] = {
    "size": (0.01, 0.12, False),
    "mass": (0.0, 2.0, False),
    "friction": (0.0, 2.0, True),
    "likeness": (0.0, 1.0, True),
    "colour": (0.0, 1.0, True),
}
"""Key -> (low, high, low included): sizes and masses the robot's world can hold."""
_REQUIRED = ("shape", "size", "mass", "colour")
_FROZEN = ConfigDict(frozen=True, extra="forbid")


class CatalogueObject(BaseModel):
    """One object of the catalogue, where it was written, and its label (if it has one)."""

    model_config = _FROZEN

    name: str
    shape: Literal["cube", "sphere", "cylinder"]
    size: float
    mass: float
    colour: tuple[float, float, float]
    friction: float = 0.8
    likeness: float | None = None
    position: Position


class Catalogue(BaseModel):
    """A validated catalogue: its objects in file order and the fixed held-out split."""

    model_config = ConfigDict(frozen=True, extra="forbid", ignored_types=(cached_property,))

    path: str
    name: str
    description: str = ""
    decisions: tuple[str, str] = ("ACCEPT", "REJECT")
    """The word run when the object is accepted, and the one when it is rejected."""
    objects: tuple[CatalogueObject, ...]
    held_out: tuple[str, ...] = ()

    @cached_property
    def content_hash(self) -> str:
        """sha256 of what the network learns from: the objects, their labels and the split
        (not the file's comments, layout or path)."""
        data = {
            "objects": [o.model_dump(exclude={"position"}) for o in self.objects],
            "held_out": list(self.held_out),
        }
        return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()

    def __getitem__(self, name: str) -> CatalogueObject:
        from groundwork.errors import UnknownNameError

        for obj in self.objects:
            if obj.name == name:
                return obj
        raise UnknownNameError("object", name, [o.name for o in self.objects])

    @property
    def training(self) -> tuple[CatalogueObject, ...]:
        """The objects trained on: every object not held out."""
        return tuple(o for o in self.objects if o.name not in self.held_out)

    @property
    def testing(self) -> tuple[CatalogueObject, ...]:
        """The held-out objects, in file order."""
        return tuple(o for o in self.objects if o.name in self.held_out)


class CatalogueError(KbError):
    """A catalogue with errors; ``diagnostics`` holds every one found."""

    def __init__(self, path: str, diagnostics: tuple[Diagnostic, ...]) -> None:
        self.path = path
        self.diagnostics = diagnostics
        errors = [d for d in diagnostics if d.code.startswith("E")]
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        super().__init__(f"{errors[0].format().splitlines()[0]}{more}")


@dataclass
class CatalogueReport:
    """What validating one catalogue found: the catalogue (when there are no errors) and the
    diagnostics, sorted by line and column."""

    path: str
    diagnostics: list[Diagnostic] = field(default_factory=list)
    catalogue: Catalogue | None = None

    @property
    def ok(self) -> bool:
        return not any(d.code.startswith("E") for d in self.diagnostics)

    def summary(self) -> str:
        """One line: the objects and the problems.

        >>> CatalogueReport("o.yaml").summary()
        'o.yaml: 0 objects: no problems'
        """
        count = len(self.catalogue.objects) if self.catalogue else 0
        head = f"{self.path}: {count} object{'s' * (count != 1)}"
        if not self.diagnostics:
            return f"{head}: no problems"
        errors = sum(d.code.startswith("E") for d in self.diagnostics)
        warnings = len(self.diagnostics) - errors
        codes = ", ".join(sorted({d.code for d in self.diagnostics}))
        return (
            f"{head}: {errors} error{'s' * (errors != 1)}, "
            f"{warnings} warning{'s' * (warnings != 1)} ({codes})"
        )


def load_catalogue(path: Path | None = None) -> Catalogue:
    """The catalogue at ``path`` (the shipped one if None); ``CatalogueError`` with every
    problem if it has errors."""
    report = validate_catalogue(path or DEFAULT_CATALOGUE)
    if report.catalogue is None:
        raise CatalogueError(report.path, tuple(report.diagnostics))
    return report.catalogue


def validate_catalogue(path: Path, shown_as: str | None = None) -> CatalogueReport:
    """Every problem of the catalogue at ``path``; the catalogue itself if there is no error."""
    shown = shown_as or str(path)
    walker = _Walker(shown)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as error:
        walker.report("E201", None, f"cannot read the file: {error.strerror or error}")
    except UnicodeDecodeError as error:
        walker.report("E201", None, f"the file is not UTF-8 text (byte {error.start})",
                      "save the file as UTF-8")  # fmt: skip
    else:
        walker.walk(text)
    report = walker.result
    report.diagnostics.sort(key=lambda d: (d.position.line, d.position.column, d.code))
    if not report.ok:
        report.catalogue = None
    return report


class _Walker:
    """Walks the YAML nodes of one catalogue, collecting objects and diagnostics."""

    def __init__(self, shown: str) -> None:
        self.file = shown
        self.result = CatalogueReport(shown)
        self.declared: list[str] = []
        """Every object name the file declares, including those whose entry had an error."""

    def at(self, node: yaml.Node | None) -> Position:
        if node is None:
            return Position(file=self.file, line=1, column=1)
        mark = node.start_mark
        return Position(file=self.file, line=mark.line + 1, column=mark.column + 1)

    def report(
        self, code: str, node: yaml.Node | None, message: str, hint: str = "",
        notes: tuple[Note, ...] = (),
    ) -> None:  # fmt: skip
        self.result.diagnostics.append(
            Diagnostic(code=code, position=self.at(node), message=message, hint=hint, notes=notes)
        )

    def walk(self, text: str) -> None:
        try:
            root = yaml.compose(text, Loader=yaml.SafeLoader)
        except yaml.MarkedYAMLError as error:
            mark = error.problem_mark
            position = (
                Position(file=self.file, line=mark.line + 1, column=mark.column + 1)
                if mark
                else Position(file=self.file, line=1, column=1)
            )
            self.result.diagnostics.append(
                Diagnostic(code="E202", position=position,
                           message=f"not valid YAML: {error.problem}",
                           hint="check the indentation and the quoting here")
            )  # fmt: skip
            return
        except yaml.YAMLError as error:
            self.report("E202", None, f"not valid YAML: {error}")
            return
        if not isinstance(root, yaml.MappingNode):
            self.report("E203", root, "a catalogue is a mapping (name:, objects:, ...)",
                        "start the file with 'objects:'")  # fmt: skip
            return
        top = self.mapping(root, TOP_KEYS, "the top level")
        name = self.text(top.get("name"), "name") or Path(self.file).stem
        description = self.text(top.get("description"), "description") or ""
        decisions = self.decisions(top.get("decisions"))
        objects = self.objects(top.get("objects"), root)
        held_out = self.held_out(top.get("held_out"))
        if self.result.ok:
            self.result.catalogue = Catalogue(
                path=self.file,
                name=name,
                description=description,
                decisions=decisions,
                objects=tuple(objects),
                held_out=held_out,
            )

    def mapping(
        self, node: yaml.MappingNode, allowed: tuple[str, ...], where: str
    ) -> dict[str, yaml.Node]:
        """The items of a fixed-key mapping, reporting repeated and unknown keys."""
        seen: dict[str, yaml.Node] = {}
        items: dict[str, yaml.Node] = {}
        for key_node, value in node.value:
            key = str(key_node.value)
            if key in seen:
                note = Note(position=self.at(seen[key]), message=f"{key!r} first given here")
                self.report("E207", key_node, f"{key!r} is given twice in {where}",
                            "keep one of them", (note,))  # fmt: skip
                continue
            seen[key] = key_node
            if key not in allowed:
                guess = closest(key, allowed)
                hint = f"did you mean {guess!r}? " if guess else ""
                self.report("E204", key_node, f"unknown key {key!r} in {where}",
                            f"{hint}({where} takes {', '.join(allowed)})")  # fmt: skip
                continue
            items[key] = value
        return items

    def text(self, node: yaml.Node | None, key: str) -> str | None:
        if node is None:
            return None
        if isinstance(node, yaml.ScalarNode):
            return node.value
        self.report("E203", node, f"{key!r} must be text")
        return None

    def number(self, node: yaml.Node, key: str, where: str) -> float | None:
        """A number in the range of ``key``, or None after a diagnostic."""
        tags = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")
        if not isinstance(node, yaml.ScalarNode) or node.tag not in tags:
            self.report("E203", node, f"{key} of {where} must be a number")
            return None
        value = float(node.value.replace("_", ""))
        low, high, low_included = RANGES[key]
        inside = (value >= low if low_included else value > low) and value <= high
        if not inside or math.isnan(value):
            bracket = "[" if low_included else "("
            self.report("E205", node, f"{key} of {where} is {node.value}, outside "
                        f"{bracket}{low:g}, {high:g}]")  # fmt: skip
            return None
        return value

    def decisions(self, node: yaml.Node | None) -> tuple[str, str]:
        if node is None:
            return ("ACCEPT", "REJECT")
        if not isinstance(node, yaml.MappingNode):
            self.report("E203", node, "decisions must be a mapping {accept: WORD, reject: WORD}")
            return ("ACCEPT", "REJECT")
        items = self.mapping(node, DECISION_KEYS, "decisions")
        words = []
        for key, default in zip(DECISION_KEYS, ("ACCEPT", "REJECT"), strict=True):
            word = self.text(items.get(key), key) or default
            if not NAME_RE.match(word):
                self.report("E210", items[key], f"{word!r} is not a word name",
                            "a word is upper case: ACCEPT")  # fmt: skip
            words.append(word)
        return (words[0], words[1])

    def objects(self, node: yaml.Node | None, root: yaml.Node) -> list[CatalogueObject]:
        if node is None or (isinstance(node, yaml.ScalarNode) and not node.value):
            self.report("E211", node or root, "the catalogue has no objects",
                        "add objects under 'objects:'")  # fmt: skip
            return []
        if not isinstance(node, yaml.MappingNode):
            self.report("E203", node, "'objects:' must be a mapping of names to properties")
            return []
        found: list[CatalogueObject] = []
        first: dict[str, yaml.Node] = {}
        for key_node, value in node.value:
            name = str(key_node.value)
            if name in first:
                note = Note(position=self.at(first[name]), message=f"{name} first defined here")
                self.report("E206", key_node, f"object {name} is defined twice",
                            "rename one of them or remove it", (note,))  # fmt: skip
                continue
            first[name] = key_node
            self.declared.append(name)
            if not NAME_RE.match(name):
                self.report("E210", key_node, f"{name!r} is not an object name",
                            "an object name is upper case: RED_BALL")  # fmt: skip
                continue
            obj = self.object(name, key_node, value)
            if obj is not None:
                found.append(obj)
        if not first:
            self.report("E211", node, "the catalogue has no objects")
        return found

    def object(self, name: str, name_node: yaml.Node, node: yaml.Node) -> CatalogueObject | None:
        where = f"object {name}"
        if not isinstance(node, yaml.MappingNode):
            self.report("E203", node, f"{where} must be a mapping of its properties",
                        "e.g. {shape: cube, size: 0.05, mass: 0.1, colour: [1, 0, 0]}")  # fmt: skip
            return None
        items = self.mapping(node, OBJECT_KEYS, where)
        values: dict[str, object] = {}
        ok = True
        for key in _REQUIRED:
            if key not in items:
                self.report("E208", name_node, f"{where} has no {key}",
                            f"every object gives {', '.join(_REQUIRED)}")  # fmt: skip
                ok = False
        for key, value in items.items():
            if key == "shape":
                shape = self.text(value, key)
                if shape not in SHAPES:
                    guess = closest(str(shape), SHAPES)
                    hint = f"did you mean {guess!r}? " if guess else ""
                    self.report("E205", value, f"shape of {where} is {shape!r}",
                                f"{hint}(a shape is {', '.join(SHAPES)})")  # fmt: skip
                    ok = False
                values[key] = shape
            elif key == "colour":
                colour = self.colour(value, where)
                ok = ok and colour is not None
                values[key] = colour
            else:
                number = self.number(value, key, where)
                ok = ok and number is not None
                values[key] = number
        if "likeness" not in items:
            self.report("W201", name_node, f"{where} has no likeness label",
                        "it can be judged but not trained on")  # fmt: skip
        if not ok:
            return None
        return CatalogueObject(name=name, position=self.at(name_node), **values)  # type: ignore[arg-type]

    def colour(self, node: yaml.Node, where: str) -> tuple[float, float, float] | None:
        if not isinstance(node, yaml.SequenceNode) or len(node.value) != 3:
            self.report("E203", node, f"colour of {where} must be [red, green, blue]",
                        "three numbers in [0, 1]: [0.8, 0.1, 0.1]")  # fmt: skip
            return None
        parts = [self.number(part, "colour", where) for part in node.value]
        if any(part is None for part in parts):
            return None
        return (float(parts[0]), float(parts[1]), float(parts[2]))  # type: ignore[arg-type]

    def held_out(self, node: yaml.Node | None) -> tuple[str, ...]:
        if node is None:
            return ()
        if not isinstance(node, yaml.SequenceNode):
            self.report("E203", node, "held_out must be a list of object names")
            return ()
        held: list[str] = []
        for item in node.value:
            name = str(item.value) if isinstance(item, yaml.ScalarNode) else ""
            if name not in self.declared:
                guess = closest(name, self.declared)
                hint = f"did you mean {guess!r}?" if guess else "list objects of 'objects:'"
                self.report("E209", item, f"held_out names {name!r}, not an object", hint)
                continue
            held.append(name)
        return tuple(held)
