"""Where lark's parser tables are cached, so a planted pickle is never loaded.

Building the ``.rg`` LALR tables costs a few hundred milliseconds per process (measured in
``benchmarks/bench_parse.py``), too much for ``rgc check`` on one file, so they are cached.
lark's own default (``cache=True``) is a pickle at a predictable name in the shared temporary
directory, which another local user can create first; unpickling it runs their code. The cache
therefore lives in a per-user directory (``$XDG_CACHE_HOME/rgdsl``, else ``~/.cache/rgdsl``),
created with mode 0o700, and a cache file is loaded only when it and its directory are owned
by the current user and writable by nobody else. Anything else (no home directory, a foreign or
loose directory, a platform without user ids) means no cache: the tables are built in memory,
which is only slower.
"""

from __future__ import annotations

import hashlib
import os
import stat
import sys
from pathlib import Path
from typing import Any

import lark
from lark import Lark

__all__ = ["cache_dir", "is_private", "open_parser"]

#: Name of the per-user cache directory below ``$XDG_CACHE_HOME`` (or ``~/.cache``).
CACHE_NAME = "rgdsl"


def cache_dir(environ: dict[str, str] | None = None) -> Path | None:
    """The per-user cache directory (not created), or ``None`` when there is no safe place."""
    env = os.environ if environ is None else environ
    base = env.get("XDG_CACHE_HOME", "")
    if not base or not os.path.isabs(base):  # the XDG spec says to ignore relative paths
        home = env.get("HOME") or (str(Path.home()) if environ is None else "")
        if not home:
            return None
        base = os.path.join(home, ".cache")
    return Path(base) / CACHE_NAME


def is_private(st: os.stat_result, uid: int, *, directory: bool) -> bool:
    """Is this (``lstat``) entry of the right kind, owned by ``uid`` and writable by it alone?"""
    kind_ok = stat.S_ISDIR(st.st_mode) if directory else stat.S_ISREG(st.st_mode)
    return kind_ok and st.st_uid == uid and not st.st_mode & (stat.S_IWGRP | stat.S_IWOTH)


def _private_dir(path: Path, uid: int) -> bool:
    """Create ``path`` with mode 0o700 if missing; is it a directory only ``uid`` can write?"""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.mkdir(mode=0o700, exist_ok=True)
        return is_private(os.lstat(path), uid, directory=True)
    except OSError:
        return False


def _cache_file(directory: Path, grammar: str, options: dict[str, Any]) -> Path:
    """A name that changes with everything the tables depend on, so a stale file is never read."""
    key = repr(
        (grammar, sorted((k, repr(v)) for k, v in options.items()), lark.__version__, sys.version)
    )
    return directory / f"rg-{hashlib.sha256(key.encode()).hexdigest()[:32]}.lark"


def open_parser(
    package: str, grammar_file: str, *, directory: Path | None = None, **options: Any
) -> Lark:
    """``Lark.open_from_package(package, grammar_file, **options)`` with a private table cache.

    ``directory`` defaults to :func:`cache_dir`; the ``transformer`` option is left out of the
    cache key (it is attached at load time, not stored).
    """
    uid = getattr(os, "getuid", lambda: None)()
    directory = cache_dir() if directory is None else directory
    if uid is None or directory is None or not _private_dir(directory, uid):
        return Lark.open_from_package(package, grammar_file, **options)
    from importlib.resources import files

    text = files(package).joinpath(grammar_file).read_text(encoding="utf-8")
    keyed = {k: v for k, v in options.items() if k != "transformer"}
    target = _cache_file(directory, text, keyed)
    try:
        st: os.stat_result | None = os.lstat(target)
    except OSError:
        st = None
    if st is not None:
        if is_private(st, uid, directory=False):
            return Lark.open_from_package(package, grammar_file, cache=str(target), **options)
        # Someone else's file (or a link, or a loose one) in our directory: never load it.
        return Lark.open_from_package(package, grammar_file, **options)
    # Build; lark writes the tables to `target` (in our private directory), then they are
    # made private whatever the umask. A concurrent reader that sees half a file fails to
    # unpickle it, and lark then rebuilds the tables in memory.
    parser = Lark.open_from_package(package, grammar_file, cache=str(target), **options)
    try:
        os.chmod(target, 0o600)
    except OSError:
        pass
    return parser
