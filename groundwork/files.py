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
import ctypes
import errno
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

from groundwork.errors import InputError, MissingFileError, OutputError, OutputExistsError
from groundwork.lock import exclusive

MANIFEST = "manifest.json"
"""The file a complete run directory holds, written last: every other file with its hash."""

READ_LIMIT = 64 << 20
"""The largest file read unless a caller says otherwise (64 MiB: a lexicon of a million words,
any scene, config, catalogue, grid or table a person writes); a larger one is refused before
it is read, so that a sparse file of gigabytes costs nothing."""

_MANIFEST_LIMIT = 64 << 20
"""The largest manifest read (a million files' names and hashes)."""

_STAGING_MARK = ".groundwork-staging"
"""The file every staging directory holds until its swap: what tells a killed writer's staging
directory from a user's directory that only looks like one."""

_NAME_ROOM = 40
"""Bytes a name leaves for the decorations of its temporary, staging and lock siblings."""

_DIGEST = re.compile(r"^[0-9a-f]{64}$")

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
    _check_replaceable(path)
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


def _check_replaceable(path: Path) -> None:
    """Refuse to rename a file over ``path`` unless it is a regular file or nothing: a FIFO, a
    device or a socket someone made there is theirs (renaming over ``/dev/null`` would replace
    it for the whole system)."""
    try:
        mode = os.stat(path, follow_symlinks=False)
    except FileNotFoundError:
        return
    except OSError as error:
        raise OutputError(path, _reason(error)) from None
    if stat.S_ISDIR(mode.st_mode):
        raise OutputError(path, "is a directory")
    if not (stat.S_ISREG(mode.st_mode) or stat.S_ISLNK(mode.st_mode)):
        raise OutputError(path, "is not a regular file (a pipe, socket or device)")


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


def read_bytes(path: Path, *, limit: int = READ_LIMIT) -> bytes:
    """The bytes of the regular file ``path``; anything else is an ``InputError``, at once.

    ``limit`` (bytes) refuses a larger file before reading it; the file is read no further
    than the size it states (a file of ``/proc`` that never ends is read as the empty file it
    says it is).
    """
    path = Path(path)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except FileNotFoundError as error:
        raise MissingFileError(path, _reason(error)) from None
    except OSError as error:
        raise InputError(path, _reason(error)) from None
    try:
        mode = os.fstat(descriptor)
        _check_regular(path, mode)
        if mode.st_size > limit:
            raise InputError(path, f"is {mode.st_size:,} bytes, more than the {limit:,} allowed")
        with os.fdopen(descriptor, "rb", closefd=False) as stream:
            return stream.read(mode.st_size)
    except OSError as error:
        raise InputError(path, _reason(error)) from None
    finally:
        os.close(descriptor)


def read_text(path: Path, *, limit: int = READ_LIMIT) -> str:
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
    except FileNotFoundError as error:
        raise MissingFileError(path, _reason(error)) from None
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
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(path, _reason(error)) from None
    with exclusive(path.parent / f".{path.name}.lock", path):
        _recover(path)
        check_run_output(path, force=force, kind=kind)  # again: another writer may have been
        staging = path.parent / f".{path.name}.staging-{os.getpid()}"
        try:
            staging.mkdir()
            (staging / _STAGING_MARK).touch()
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
    problem = _not_ours(path)
    if problem:
        raise OutputError(
            path,
            f"it is not a {kind} groundwork wrote ({problem}), and replacing it would "
            "delete it; give a new or empty directory",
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
    if not manifest_path.exists() and not manifest_path.is_symlink():
        raise InputError(
            path,
            f"is an incomplete {kind}: it has no {MANIFEST} (interrupted, or written by an"
            " older version); write it again",
        )
    manifest = _read_manifest(manifest_path)
    for name, digest in manifest.files.items():
        member = path / name
        if not _regular_member(path, name):
            problem = (
                f"{name} is not a regular file (a symbolic link, pipe or device)"
                if os.path.lexists(member)
                else f"{name} is missing"
            )
            raise InputError(path, f"is an incomplete {kind}: {problem}")
        checked = verify if isinstance(verify, bool) else name in verify
        if checked and _sha256(member) != digest:
            raise InputError(member, f"does not match the {kind}'s manifest: it was changed")
    return manifest


def _read_manifest(manifest_path: Path) -> Manifest:
    """The manifest at ``manifest_path``, refused unless it is exactly what ``_write_manifest``
    writes: a kind and a mapping of relative file names to SHA-256 digests."""
    if manifest_path.is_symlink():
        raise InputError(manifest_path, "is a symbolic link, not a manifest groundwork wrote")
    try:
        data = json.loads(read_text(manifest_path, limit=_MANIFEST_LIMIT))
    except (ValueError, RecursionError):
        data = None
    if (
        not isinstance(data, dict)
        or set(data) != {"kind", "files"}
        or not isinstance(data["kind"], str)
        or not isinstance(data["files"], dict)
        or not all(
            isinstance(digest, str) and _DIGEST.match(digest) for digest in data["files"].values()
        )
    ):
        raise InputError(manifest_path, "is not a manifest groundwork wrote")
    return Manifest(kind=data["kind"], files=data["files"])


def _regular_member(path: Path, name: str) -> bool:
    """Whether ``name`` is a regular file inside ``path``, reached through no symbolic link."""
    relative = Path(name)
    if relative.is_absolute() or ".." in relative.parts or not relative.parts:
        return False
    place = path
    for part in relative.parts:
        place = place / part
        if place.is_symlink():
            return False
    try:
        return stat.S_ISREG(os.stat(place, follow_symlinks=False).st_mode)
    except OSError:
        return False


def _not_ours(path: Path) -> str | None:
    """Why ``path`` cannot be proven a run directory groundwork wrote, or None when it is one:
    its manifest is ours, lists every file the directory holds and nothing else, and every
    hash matches (so replacing it deletes nothing but a run)."""
    manifest_path = path / MANIFEST
    if not manifest_path.exists() and not manifest_path.is_symlink():
        return f"it has no {MANIFEST}"  # a user's directory, or a run cut short before its end
    try:
        manifest = check_complete(path, verify=True)
    except InputError as error:
        return str(error)
    try:
        held = {
            member.relative_to(path).as_posix()
            for member in path.rglob("*")
            if not member.is_dir() or member.is_symlink()
        }
    except OSError as error:
        return _reason(error)
    strangers = sorted(held - set(manifest.files) - {MANIFEST})
    if strangers:
        return f"{strangers[0]} is not in its {MANIFEST}"
    return None


def check_writable(path: Path, *, directory: bool = False) -> None:
    """Refuse now, before any work, an output ``path`` (a file, or a ``directory`` to fill)
    that could not be written: a directory where a file is meant or the reverse, a special
    file, a file on the way, or a place without write permission."""
    path = Path(path)
    most = _name_max(path)
    limit = most - _NAME_ROOM
    if len(os.fsencode(path.name)) > limit or any(
        len(os.fsencode(part)) > most for part in path.parent.parts
    ):
        raise OutputError(
            path, f"a name in it is longer than the {limit} bytes a name may have here; shorten it"
        )
    try:
        there = path.exists() or path.is_symlink()
    except OSError as error:
        raise OutputError(path, _reason(error)) from None
    if there:
        if directory != path.is_dir():
            raise OutputError(path, "is a file, not a directory" if directory else "is a directory")
        if not directory and not path.is_file():
            raise OutputError(path, "is not a regular file (a pipe, socket or device)")
    place = path if directory and path.is_dir() else _existing_parent(path)
    if not place.is_dir():
        raise OutputError(path, f"{place} is a file, not a directory")
    if not os.access(place, os.W_OK | os.X_OK):
        raise OutputError(path, f"{place} is not writable (permission denied)")


def _name_max(path: Path) -> int:
    """The longest name, in bytes, the file system holding ``path`` allows."""
    try:
        return os.pathconf(_existing_parent(path), "PC_NAME_MAX")
    except (OSError, ValueError):
        return 255


def _existing_parent(path: Path) -> Path:
    """The nearest of ``path``'s parents that exists (a file, if one is on the way)."""
    place = path.parent
    while not (os.path.lexists(place)):
        place = place.parent
    return place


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
        if member.is_file() and member.name != _STAGING_MARK
    }
    write_json(staging / MANIFEST, {"kind": kind, "files": files})


def _holds_something(path: Path) -> bool:
    try:
        return path.is_dir() and any(path.iterdir())
    except OSError as error:
        raise OutputError(path, _reason(error)) from None


def _recover(path: Path) -> None:
    """Clear what interrupted writers of ``path`` left beside it (the lock is held, so no live
    writer owns any of it): a staging directory, known by its mark, is removed; a complete run
    hidden by an interrupted swap is put back at ``path`` if nothing is there, else removed
    (it is the run a finished swap replaced). A directory that only looks like one of these is
    left alone."""
    pattern = re.compile(rf"^\.{re.escape(path.name)}\.(staging|old)-\d+$")
    try:
        siblings = sorted(
            (sibling for sibling in path.parent.iterdir() if pattern.match(sibling.name)),
            key=lambda sibling: (".old-" in sibling.name, sibling.name),  # newest run first
        )
    except OSError as error:
        raise OutputError(path, _reason(error)) from None
    for sibling in siblings:
        if sibling.is_symlink() or not sibling.is_dir():
            continue
        if (sibling / _STAGING_MARK).is_file() and not (sibling / _STAGING_MARK).is_symlink():
            shutil.rmtree(sibling, ignore_errors=True)
        elif _not_ours(sibling) is None:
            if _holds_something(path):
                shutil.rmtree(sibling, ignore_errors=True)
            else:
                _rename(sibling, path)


def _swap(staging: Path, path: Path) -> None:
    """Put the complete ``staging`` where ``path`` is, removing the old one after.

    Where the kernel can (Linux's ``renameat2``), the two are exchanged in one step, so there
    is always a run at ``path``; elsewhere a kill between the two renames leaves a complete
    run beside it, which the next writer puts back (``_recover``)."""
    try:
        (staging / _STAGING_MARK).unlink()
        if path.exists() and _exchange(staging, path):
            shutil.rmtree(staging, ignore_errors=True)
            return
        old = path.parent / f".{path.name}.old-{os.getpid()}"
        if path.exists():
            os.replace(path, old)
        try:
            os.replace(staging, path)
        except OSError:
            if old.exists() and not path.exists():
                os.replace(old, path)
            raise
    except OSError as error:
        raise OutputError(path, _reason(error)) from None
    shutil.rmtree(old, ignore_errors=True)


def _rename(source: Path, target: Path) -> None:
    try:
        os.replace(source, target)
    except OSError as error:
        raise OutputError(target, _reason(error)) from None


_AT_FDCWD = -100
_RENAME_EXCHANGE = 2


def _exchange(first: Path, second: Path) -> bool:
    """Exchange two paths atomically (``renameat2(RENAME_EXCHANGE)``); False where the kernel,
    the C library or the file system cannot."""
    function = getattr(ctypes.CDLL(None, use_errno=True), "renameat2", None)
    if function is None:
        return False
    result = function(
        _AT_FDCWD, os.fsencode(first), _AT_FDCWD, os.fsencode(second), _RENAME_EXCHANGE
    )
    if result == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(code, os.strerror(code))


def _check_regular(path: Path, mode: os.stat_result) -> None:
    if stat.S_ISDIR(mode.st_mode):
        raise InputError(path, "is a directory, not a file")
    if not stat.S_ISREG(mode.st_mode):
        raise InputError(path, "is not a regular file (a pipe, socket or device); give a file")


def _sha256(path: Path) -> str:
    """The SHA-256 of the regular file ``path``, read no further than the size it states (a
    file of ``/proc`` that never ends is read as the empty file it says it is)."""
    digest = hashlib.sha256()
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_NOFOLLOW)
    except OSError as error:
        raise InputError(path, _reason(error)) from None
    try:
        mode = os.fstat(descriptor)
        _check_regular(path, mode)
        left = mode.st_size
        while left > 0:
            block = os.read(descriptor, min(left, 1 << 20))
            if not block:
                break
            digest.update(block)
            left -= len(block)
    except OSError as error:
        raise InputError(path, _reason(error)) from None
    finally:
        os.close(descriptor)
    return digest.hexdigest()


def _reason(error: OSError) -> str:
    return (error.strerror or str(error)).lower()
