"""The one way groundwork reads and writes files: whole or not at all, never blocking.

Every write goes to a temporary file in the target's own directory and is renamed over the
target only once it is complete (``os.replace`` is atomic on POSIX), so a killed process leaves
the old file or the new one, never half of either. Directories of results (a training run, a
replication) are written the same way as a whole: into a staging directory, with a
``manifest.json`` written last, swapped into place when complete, under a lock that refuses a
second writer at once.

Reading refuses what is not a regular file (a FIFO would block forever, a device never ends)
before opening it, and turns every ``OSError`` and undecodable byte into an ``InputError`` that
names the path.

>>> import tempfile
>>> folder = Path(tempfile.mkdtemp())
>>> write_text(folder / "a" / "note.txt", "whole")  # doctest: +ELLIPSIS
PosixPath('.../a/note.txt')
>>> read_text(folder / "a" / "note.txt")
'whole'
>>> with run_directory(folder / "run", kind="training run") as staging:
...     _ = write_text(staging / "seed-0.json", "{}")
>>> sorted(check_complete(folder / "run", kind="training run").files)
['seed-0.json']
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import shutil
import stat
import tempfile
from collections.abc import Collection, Iterator
from dataclasses import dataclass
from pathlib import Path

from groundwork.errors import InputError, OutputError, OutputExistsError

MANIFEST = "manifest.json"
"""The file a complete run directory holds, written last: every other file with its hash."""

_MANIFEST_LIMIT = 64 << 20
"""The largest manifest read (a million files' names and hashes)."""

_UMASK = os.umask(0)
os.umask(_UMASK)


@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary sibling of ``path`` to write, renamed to ``path`` if the block succeeds.

    For libraries that write to a path themselves (safetensors, matplotlib, imageio): the
    temporary name keeps ``path``'s suffix, so they pick the same format. On an error the
    temporary file is removed and ``path`` is untouched.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        descriptor, name = tempfile.mkstemp(
            dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}"
        )
        os.close(descriptor)
    except OSError as error:
        check_writable(path)  # says why, when it can: a file on the way, no permission
        raise OutputError(path, _reason(error)) from None
    temporary = Path(name)
    try:
        yield temporary
        os.chmod(temporary, 0o666 & ~_UMASK)
        os.replace(temporary, path)
    except OSError as error:
        temporary.unlink(missing_ok=True)
        raise OutputError(path, _reason(error)) from None
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def write_bytes(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` whole (its directory made if need be); returns ``path``."""
    path = Path(path)
    with atomic_path(path) as temporary, open(temporary, "wb") as stream:
        stream.write(data)
        stream.flush()
        os.fsync(stream.fileno())
    return path


def write_text(path: Path, text: str) -> Path:
    """Write ``text`` to ``path`` as UTF-8, whole; returns ``path``."""
    return write_bytes(path, text.encode("utf-8"))


def write_json(path: Path, data: object) -> Path:
    """Write ``data`` as indented JSON; NaN and infinity are refused (they are not JSON)."""
    try:
        text = json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False)
    except ValueError:
        raise OutputError(path, "the data holds NaN or infinity, which JSON cannot hold") from None
    return write_text(path, text + "\n")


def read_bytes(path: Path, *, limit: int | None = None) -> bytes:
    """The bytes of the regular file ``path``; anything else is an ``InputError``, at once.

    ``limit`` (bytes) refuses a larger file before reading it.
    """
    path = Path(path)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as error:
        raise InputError(path, _reason(error)) from None
    try:
        mode = os.fstat(descriptor)
        _check_regular(path, mode)
        if limit is not None and mode.st_size > limit:
            raise InputError(path, f"is {mode.st_size:,} bytes, more than the {limit:,} allowed")
        with os.fdopen(descriptor, "rb", closefd=False) as stream:
            return stream.read()
    except OSError as error:
        raise InputError(path, _reason(error)) from None
    finally:
        os.close(descriptor)


def read_text(path: Path, *, limit: int | None = None) -> str:
    """The UTF-8 text of the regular file ``path``; bytes that are not UTF-8 name their offset."""
    data = read_bytes(path, limit=limit)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise InputError(path, f"is not UTF-8 text (byte {error.start})", line=line) from None


def check_file(path: Path) -> None:
    """Refuse ``path`` now, without opening it, unless it is a regular file that exists."""
    path = Path(path)
    try:
        mode = os.stat(path)
    except OSError as error:
        raise InputError(path, _reason(error)) from None
    _check_regular(path, mode)


@dataclass(frozen=True)
class Manifest:
    """What a complete run directory holds: its kind and every file with its SHA-256."""

    kind: str
    files: dict[str, str]


@contextlib.contextmanager
def run_directory(path: Path, *, force: bool = False, kind: str = "run") -> Iterator[Path]:
    """Write a directory of results whole: yields a staging directory to fill.

    A lock next to ``path`` refuses a second writer at once; an existing ``path`` that holds
    anything is refused unless ``force``, and even then it is replaced only when the new
    directory is complete (its manifest written), so an interrupted run leaves the old one as
    it was. ``force`` replaces only a run directory (one with a manifest): a directory of other
    files is never deleted. What interrupted writers left beside ``path`` is cleared under the
    lock.
    """
    path = Path(path)
    check_run_output(path, force=force, kind=kind)
    with _locked(path):
        check_run_output(path, force=force, kind=kind)  # again: another writer may have been
        _remove_leftovers(path)
        staging = path.parent / f".{path.name}.staging-{os.getpid()}"
        try:
            staging.mkdir(parents=True)
        except OSError as error:
            raise OutputError(path, _reason(error)) from None
        try:
            yield staging
            _write_manifest(staging, kind)
            _swap(staging, path)
        finally:
            shutil.rmtree(staging, ignore_errors=True)


def check_run_output(path: Path, *, force: bool = False, kind: str = "run") -> None:
    """Refuse now, before any work, a run directory ``run_directory`` would refuse: a place
    that cannot be written, an existing ``path`` that holds anything (unless ``force``), and,
    even with ``force``, a directory of other files than a run (it has no manifest), which
    replacing would delete."""
    path = Path(path)
    check_writable(path, directory=True)
    if not _holds_something(path):
        return
    if not force:
        raise OutputExistsError(path, kind)
    if not (path / MANIFEST).is_file():
        raise OutputError(
            path,
            f"it holds files that are not a {kind} groundwork wrote (no {MANIFEST}), "
            "which replacing it would delete; give a new or empty directory",
        )


def check_complete(
    path: Path, *, kind: str = "run", verify: bool | Collection[str] = False
) -> Manifest:
    """The manifest of the run directory ``path``; an incomplete or damaged one is refused.

    ``verify`` also checks the hash of every file (``True``) or of the files named (a flipped
    bit in them is then found).
    """
    path = Path(path)
    if not path.is_dir():
        raise InputError(path, f"is not a {kind} directory" if path.exists() else "does not exist")
    manifest_path = path / MANIFEST
    if not manifest_path.exists():
        raise InputError(
            path,
            f"is an incomplete {kind}: it has no {MANIFEST} (interrupted, or written by an"
            " older version); write it again",
        )
    try:
        data = json.loads(read_text(manifest_path, limit=_MANIFEST_LIMIT))
        manifest = Manifest(kind=str(data["kind"]), files=dict(data["files"]))
    except (ValueError, KeyError, TypeError):
        raise InputError(manifest_path, "is not a manifest groundwork wrote") from None
    for name, digest in manifest.files.items():
        member = path / name
        if Path(name).is_absolute() or ".." in Path(name).parts or not member.is_file():
            raise InputError(path, f"is an incomplete {kind}: {name} is missing")
        checked = verify if isinstance(verify, bool) else name in verify
        if checked and _sha256(member) != digest:
            raise InputError(member, f"does not match the {kind}'s manifest: it was changed")
    return manifest


def check_writable(path: Path, *, directory: bool = False) -> None:
    """Refuse now, before any work, an output ``path`` (a file, or a ``directory`` to fill)
    that could not be written: a directory where a file is meant or the reverse, a special
    file, a file on the way, or a place without write permission."""
    path = Path(path)
    if path.exists() or path.is_symlink():
        if directory != path.is_dir():
            raise OutputError(path, "is a file, not a directory" if directory else "is a directory")
        if not directory and not path.is_file():
            raise OutputError(path, "is not a regular file (a pipe, socket or device)")
    place = path if directory and path.is_dir() else path.parent
    while not place.exists():
        place = place.parent
    if not place.is_dir():
        raise OutputError(path, f"{place} is a file, not a directory")
    if not os.access(place, os.W_OK | os.X_OK):
        raise OutputError(path, f"{place} is not writable (permission denied)")


def slug(text: str | None, fallback: str) -> str:
    """A safe file name from ``text`` (a lexicon's name, say), never a path: letters, digits,
    ``-``, ``_`` and ``.``, at most 64 of them, not hidden; ``fallback`` if nothing is left.

    >>> slug("../../victim", "lexicon"), slug("My Lexicon 2", "lexicon"), slug("..", "lexicon")
    ('victim', 'my-lexicon-2', 'lexicon')
    """
    cleaned = re.sub(r"[^\w.-]+", "-", (text or "").casefold(), flags=re.ASCII)
    return cleaned.strip("-._")[:64].strip("-._") or fallback


def _write_manifest(staging: Path, kind: str) -> None:
    files = {
        member.relative_to(staging).as_posix(): _sha256(member)
        for member in sorted(staging.rglob("*"))
        if member.is_file()
    }
    write_json(staging / MANIFEST, {"kind": kind, "files": files})


def _holds_something(path: Path) -> bool:
    try:
        return path.is_dir() and any(path.iterdir())
    except OSError as error:
        raise OutputError(path, _reason(error)) from None


def _remove_leftovers(path: Path) -> None:
    """Remove the staging and old directories interrupted writers of ``path`` left (the lock
    is held, so no live writer owns one)."""
    prefixes = (f".{path.name}.staging-", f".{path.name}.old-")
    for sibling in path.parent.iterdir():
        if sibling.name.startswith(prefixes) and sibling.is_dir():
            shutil.rmtree(sibling, ignore_errors=True)


def _swap(staging: Path, path: Path) -> None:
    """Put the complete ``staging`` where ``path`` is, removing the old one after."""
    old = path.parent / f".{path.name}.old-{os.getpid()}"
    try:
        if path.exists():
            os.replace(path, old)
        os.replace(staging, path)
    except OSError as error:
        if old.exists() and not path.exists():
            os.replace(old, path)
        raise OutputError(path, _reason(error)) from None
    shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    """Hold ``.NAME.lock`` beside ``path``; a live holder is refused, a dead one's lock is taken."""
    lock = path.parent / f".{path.name}.lock"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(path, _reason(error)) from None
    for _ in range(2):
        try:
            descriptor = os.open(lock, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
            break
        except FileExistsError:
            holder = _holder(lock)
            if holder is not None and _alive(holder):
                raise OutputError(path, f"another process (pid {holder}) is writing it") from None
            lock.unlink(missing_ok=True)
        except OSError as error:
            raise OutputError(path, _reason(error)) from None
    else:
        raise OutputError(path, f"could not take the lock {lock}")
    try:
        os.write(descriptor, str(os.getpid()).encode())
        os.close(descriptor)
        yield
    finally:
        lock.unlink(missing_ok=True)


def _holder(lock: Path) -> int | None:
    try:
        return int(lock.read_text().strip() or "0") or None
    except (OSError, ValueError):
        return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _check_regular(path: Path, mode: os.stat_result) -> None:
    if stat.S_ISDIR(mode.st_mode):
        raise InputError(path, "is a directory, not a file")
    if not stat.S_ISREG(mode.st_mode):
        raise InputError(path, "is not a regular file (a pipe, socket or device); give a file")


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _reason(error: OSError) -> str:
    return (error.strerror or str(error)).lower()
