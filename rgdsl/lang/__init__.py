"""rgdsl.lang: the ``.rg`` grammar language — parser, compiler, checker and formatter.

Layers, imported in one direction: ``ast`` (syntax tree) ← ``parse`` (text → tree, with
``syntax_errors``) ← ``values``/``lower`` (tree → :class:`~rgdsl.derive.grammar.Grammar`) ←
``compile`` (the pipeline, ending in the analyses of :mod:`rgdsl.derive.analysis`) ←
``fmt`` (formatter); ``dot`` imports the original's DOT files. Diagnostics are rendered as
text, JSON, SARIF or GitHub annotations by :mod:`rgdsl.diag.render`, for every stage.
The language is specified in ``docs/language.md``; every diagnostic code is listed in
``docs/diagnostics.md``.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from rgdsl.derive.grammar import Grammar
from rgdsl.diag import Diagnostic, RgSyntaxError
from rgdsl.lang import ast
from rgdsl.lang.compile import compile_source, raise_for, read_source
from rgdsl.lang.parse import parse_text

__all__ = [
    "check_file",
    "compile_source",
    "format_source",
    "load_grammar",
    "parse_file",
    "parse_string",
]


def parse_string(text: str, *, path: str = "<string>") -> ast.Module:
    """Parse ``.rg`` text into its syntax tree; raises :class:`RgSyntaxError` listing every
    syntax error (``.diagnostics``)."""
    module, diags = parse_text(text, path=path)
    if module is None:
        first = diags[0] if diags else None
        raise RgSyntaxError(f"{first}" if first else f"{path}: syntax error", diags)
    return module


def parse_file(path: str | Path) -> ast.Module:
    """Parse a ``.rg`` file (see :func:`parse_string`)."""
    text, diags = read_source(path)
    if text is None:
        raise RgSyntaxError(str(diags[0]), diags)
    return parse_string(text, path=str(path))


def load_grammar(name_or_path: str | Path) -> Grammar:
    """The compiled grammar of a shipped name (``"standard"``) or a ``.rg`` path.

    Raises :class:`~rgdsl.diag.GrammarError` (with ``.diagnostics``) when it does not compile,
    and :class:`~rgdsl.diag.ConfigError` when the name is neither a file nor shipped. The
    grammar records ``source_path`` and ``source_text``. Warnings do not stop loading.
    """
    from rgdsl.resources import resolve

    path = resolve("grammars", name_or_path)
    try:
        stat = path.stat()
    except OSError:
        return _load(str(path), 0, 0)
    return _load(str(path), stat.st_mtime_ns, stat.st_size)


@lru_cache(maxsize=32)
def _load(path: str, mtime_ns: int, size: int) -> Grammar:
    """Compile ``path``; cached per (path, mtime, size) since grammars are immutable."""
    text, diags = read_source(path)
    if text is None:
        raise_for(path, diags)
    grammar, diags = compile_source(text, path=path)  # type: ignore[arg-type]
    if grammar is None:
        raise_for(path, diags)
    return grammar  # type: ignore[return-value]


def check_file(path: str | Path) -> list[Diagnostic]:
    """Every diagnostic of a ``.rg`` file (errors and warnings), sorted by position."""
    text, diags = read_source(path)
    if text is None:
        return diags
    return compile_source(text, path=str(path))[1]


def format_source(text: str, *, path: str = "<string>") -> str:
    """The canonical formatting of ``text`` (see :mod:`rgdsl.lang.fmt`)."""
    from rgdsl.lang.fmt import format_text

    return format_text(text, path=path)
