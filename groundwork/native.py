"""Native libraries' own printing, kept off the process's standard streams."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def native_output_silenced(streams: tuple[int, ...] = (1,)) -> Iterator[None]:
    """Silence what C code prints on the given file descriptors (1: stdout, where PyBullet's
    URDF loader reports every merged link and HiGHS prints its banner, so that
    ``--format json`` output stays clean; 2: stderr). Python's own streams are flushed first
    and untouched otherwise."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved: list[tuple[int, int]] = []
    try:
        for fd in streams:
            saved.append((fd, os.dup(fd)))
    except OSError:  # no such descriptor (an embedded interpreter): nothing to hide
        pass
    try:
        with open(os.devnull, "w") as devnull:
            for fd, _ in saved:
                os.dup2(devnull.fileno(), fd)
            yield
    finally:
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)
