"""Output paths of every ``rgc`` command: checked before any work, written atomically.

A command that writes a file checks the path first (:func:`check_output`), so an evaluation
or a search never runs only to fail at the end on a missing folder, and writes through
:func:`atomic_output`: the content goes to a temporary file beside the target, which replaces
the target only once it is complete. An interrupted or failed write therefore leaves the old
file (or none) rather than half a file, and every problem becomes one sentence naming the
option, the path and the fix instead of an ``OSError`` traceback.

Special files that already exist (``/dev/null``, ``/dev/stdout``, a FIFO) are written in place:
replacing them would be wrong, and they hold nothing to lose.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import stat
from collections.abc import Iterator
from pathlib import Path

from rgdsl.diag import ConfigError

__all__ = ["atomic_output", "check_output", "check_output_dir", "write_text"]


def _nearest_existing(path: Path) -> Path:
    """The closest ancestor of ``path`` that exists (the filesystem root at worst)."""
    for parent in path.parents:
        if os.path.lexists(parent):
            return parent
    return Path(path.anchor or ".")


def _reason(err: OSError) -> str:
    return (err.strerror or str(err)).lower()


def _check_folder(folder: Path, option: str, path: Path) -> None:
    """``folder`` exists, is a folder and accepts new files, or a ConfigError says why."""
    if not folder.exists():
        existing = _nearest_existing(folder)
        if existing.exists() and not existing.is_dir():
            raise ConfigError(
                f"{option} {path}: {existing} is a file, not a folder, so nothing can be written "
                f"below it; choose a path in an existing folder."
            )
        raise ConfigError(
            f"{option} {path}: the folder {folder} does not exist; create it first "
            f"(mkdir -p {folder}) or choose a path in an existing folder."
        )
    if not folder.is_dir():
        raise ConfigError(
            f"{option} {path}: {folder} is a file, not a folder, so nothing can be written "
            f"below it; choose a path in an existing folder."
        )
    try:  # os.access cannot tell (root, read-only mounts, /proc): try what the write will do
        probe = _reserve(folder, ".rgc-write-check", "")
    except OSError as err:
        raise ConfigError(
            f"{option} {path}: cannot create files in {folder} ({_reason(err)}); choose a "
            f"folder you can write to."
        ) from None
    probe.unlink()


def check_output(path: Path, option: str, *, suffixes: tuple[str, ...] = ()) -> Path:
    """``path`` if a file can be written there, else a ConfigError naming ``option``.

    Run this before the work whose result goes to ``path``. An existing regular file is fine
    (it will be replaced), so is an existing special file such as ``/dev/null``. ``suffixes``,
    when given, are the only file types the writer knows (e.g. ``(".gif", ".mp4")``).
    """
    if suffixes and path.suffix.lower() not in suffixes:
        raise ConfigError(
            f"{option} {path}: unsupported file type {path.suffix or '(no suffix)'!r}; use "
            f"{' or '.join(suffixes)}."
        )
    if path.is_dir():
        raise ConfigError(
            f"{option} {path}: this is a folder; give the name of a file to write inside it."
        )
    if path.exists() and not path.is_file():
        if not os.access(path, os.W_OK):
            raise ConfigError(f"{option} {path}: this special file cannot be written to.")
        return path
    _check_folder(path.parent if str(path.parent) else Path("."), option, path)
    if path.exists() and not os.access(path, os.W_OK):
        raise ConfigError(
            f"{option} {path}: the file is read-only; make it writable or choose another path."
        )
    return path


def check_output_dir(path: Path, option: str) -> Path:
    """Create the output folder ``path`` (and missing parents), or a ConfigError says why."""
    if path.exists() and not path.is_dir():
        raise ConfigError(
            f"{option} {path}: this is a file, not a folder; give a folder to write into."
        )
    existing = path if path.exists() else _nearest_existing(path)
    if not existing.is_dir():
        raise ConfigError(
            f"{option} {path}: {existing} is a file, not a folder, so no folder can be created "
            f"below it; choose another path."
        )
    _check_folder(existing, option, path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ConfigError(f"{option} {path}: cannot create the folder ({_reason(err)}).") from None
    return path


def _reserve(folder: Path, stem: str, suffix: str) -> Path:
    """A new empty file in ``folder`` that no one else can have (``O_EXCL``), mode per umask."""
    while True:
        candidate = folder / f"{stem}.{secrets.token_hex(4)}.tmp{suffix}"
        try:
            fd = os.open(candidate, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return candidate


@contextlib.contextmanager
def atomic_output(path: Path, option: str) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` to write; it replaces ``path`` on success.

    The temporary name keeps ``path``'s suffix, so writers that pick a format by extension
    (imageio, matplotlib, Graphviz) behave as for ``path`` itself. On any exception the
    temporary file is removed and ``path`` is untouched; an ``OSError`` becomes a ConfigError.
    """
    check_output(path, option)
    if path.exists() and not path.is_file():  # /dev/null and friends: nothing to replace
        try:
            yield path
        except OSError as err:
            raise ConfigError(f"{option} {path}: writing failed ({_reason(err)}).") from None
        return
    folder = path.parent if str(path.parent) else Path(".")
    try:
        temp = _reserve(folder, f".{path.stem}", path.suffix)
    except OSError as err:
        raise ConfigError(
            f"{option} {path}: cannot create files in {folder} ({_reason(err)}); choose a "
            f"folder you can write to."
        ) from None
    try:
        yield temp
        if path.exists():  # keep the permissions of the file being replaced
            os.chmod(temp, stat.S_IMODE(os.stat(path).st_mode))
        os.replace(temp, path)
    except OSError as err:
        temp.unlink(missing_ok=True)
        raise ConfigError(
            f"{option} {path}: writing failed ({_reason(err)}); {path} was left as it was."
        ) from None
    except BaseException:
        temp.unlink(missing_ok=True)
        raise


def write_text(path: Path, text: str, option: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_output`)."""
    with atomic_output(path, option) as temp:
        temp.write_text(text, encoding="utf-8")
