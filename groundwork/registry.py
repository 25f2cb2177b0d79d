"""Open lists by name: robots, network architectures, importers (after Gymnasium's registry).

An entry is a ``"module:attribute"`` string, imported only when it is loaded, so listing the
names costs nothing. Packages outside groundwork add entries with a Python entry point in the
registry's group (``[project.entry-points."groundwork.robots"]``), or at run time with
``register``.

>>> shapes = Registry("shape", {"path": "pathlib:Path"})
>>> shapes.load("path").__name__
'Path'
>>> shapes.register("purepath", "pathlib:PurePath")
>>> shapes.names()
('path', 'purepath')
>>> try:
...     shapes.load("pth")
... except UnknownNameError as error:
...     print(error)
unknown shape 'pth'; did you mean 'path'? (known: path, purepath)
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from importlib.metadata import entry_points
from typing import Any

from groundwork.errors import UnknownNameError


class Registry:
    """Named entries of one kind, each a ``"module:attribute"`` or the object itself."""

    def __init__(self, kind: str, entries: Mapping[str, str], group: str | None = None) -> None:
        self.kind = kind
        self.group = group if group is not None else f"groundwork.{kind}s"
        self._entries: dict[str, object] = dict(entries)
        self._plugins_read = False

    def register(self, name: str, target: object) -> None:
        """Add ``name`` (or replace it): ``target`` is ``"module:attribute"`` or the object."""
        if isinstance(target, str) and ":" not in target:
            raise ValueError(f"a {self.kind} entry is 'module:attribute', not {target!r}")
        self._entries[name] = target

    def names(self) -> tuple[str, ...]:
        """Every registered name: built-in ones first, then the plugins', in order."""
        self._read_plugins()
        return tuple(self._entries)

    def __contains__(self, name: object) -> bool:
        return name in self.names()

    def load(self, name: str) -> Any:
        """The object registered as ``name``, imported now; an unknown name lists the known."""
        if name not in self:
            raise UnknownNameError(self.kind, name, self.names())
        target = self._entries[name]
        if isinstance(target, str):
            module, _, attribute = target.partition(":")
            target = getattr(importlib.import_module(module), attribute)
            self._entries[name] = target
        return target

    def _read_plugins(self) -> None:
        if self._plugins_read:
            return
        self._plugins_read = True
        for point in entry_points(group=self.group):
            self._entries.setdefault(point.name, point.value)
