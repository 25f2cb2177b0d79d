"""The one cache directory of groundwork: prepared robot models, compiled kernels.

Nothing is written into the source tree or the working directory: ``$GROUNDWORK_CACHE`` if
set, else ``$XDG_CACHE_HOME/groundwork``, else ``~/.cache/groundwork``.
"""

from __future__ import annotations

import os
from pathlib import Path

CACHE_VARIABLE = "GROUNDWORK_CACHE"
"""Environment variable naming the cache directory (else ``$XDG_CACHE_HOME/groundwork``)."""


def cache_dir() -> Path:
    """Where prepared files go: ``$GROUNDWORK_CACHE``, else ``$XDG_CACHE_HOME/groundwork``,
    else ``~/.cache/groundwork``."""
    if os.environ.get(CACHE_VARIABLE):
        return Path(os.environ[CACHE_VARIABLE])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "groundwork"
