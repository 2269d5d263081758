"""Locate the grammars and terrains that ship with rgdsl, by name or by path.

Shipped files live in the repository's top-level ``grammars/`` and ``terrains/`` folders and
are installed as the packages ``rgdsl.grammars`` and ``rgdsl.terrains``. A name such as
``standard`` resolves to the shipped ``standard.rg``; anything that looks like a path (it
exists, or has a suffix or a separator) is taken as a path.
"""

from __future__ import annotations

from pathlib import Path

from rgdsl.diag import ConfigError

__all__ = ["list_shipped", "resolve", "shipped_dir"]

_KINDS = {"grammars": ".rg", "terrains": ".toml"}


def shipped_dir(kind: str) -> Path:
    """The folder holding the shipped files of ``kind`` (``"grammars"`` or ``"terrains"``)."""
    # this module's own file, not ``rgdsl.__file__``: where a folder named ``rgdsl`` (even an
    # empty one) lies on sys.path before the installed package, as the working directory does
    # in Ray workers, ``rgdsl`` imports as a namespace package whose ``__file__`` is None,
    # while its modules, this one included, still load from the installed package
    here = Path(__file__).resolve().parent
    for candidate in (here / kind, here.parent / kind):
        if candidate.is_dir() and any(candidate.glob(f"*{_KINDS[kind]}")):
            return candidate
    raise ConfigError(f"rgdsl's shipped {kind} folder is missing (looked in {here / kind})")


def list_shipped(kind: str) -> list[str]:
    """Names of the shipped files of ``kind``, sorted."""
    return sorted(p.stem for p in shipped_dir(kind).glob(f"*{_KINDS[kind]}"))


def resolve(kind: str, name_or_path: str | Path) -> Path:
    """Path of a shipped file by name, or the given path.

    Raises ``ConfigError`` naming the shipped choices when neither exists.
    """
    text = str(name_or_path)
    path = Path(text)
    suffix = _KINDS[kind]
    if path.exists() or path.suffix or "/" in text or "\\" in text:
        if not path.exists():
            raise ConfigError(f"{text}: no such file")
        return path
    candidate = shipped_dir(kind) / f"{text}{suffix}"
    if candidate.exists():
        return candidate
    choices = ", ".join(list_shipped(kind))
    raise ConfigError(
        f"{text!r} is neither a file nor a shipped {kind[:-1]}. Shipped {kind}: {choices}. "
        f"Pass a path to use your own file."
    )
