"""Grammars named by an argument: a shipped name, a ``.rg`` path or an original ``.dot`` file.

Every command that takes a grammar, and every script that wants the same rules, goes through
:func:`load_grammar_arg`, so ``rgc derive X``, ``rgc search X`` and ``rgc check X`` always mean
the same file. :func:`check_grammar_file` is the checking mode (every diagnostic, no
exception) that ``rgc check`` renders, for both formats. :func:`grammar_of_design` finds the
grammar a design file was derived with.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import TYPE_CHECKING

from rgdsl.diag import ConfigError, RgError

if TYPE_CHECKING:
    from rgdsl.derive.designfile import Design
    from rgdsl.derive.grammar import Grammar
    from rgdsl.diag.render import FileReport

__all__ = ["check_grammar_file", "grammar_of_design", "is_dot", "load_grammar_arg"]


def is_dot(spec: str | Path) -> bool:
    """Whether ``spec`` names an original RoboGrammar DOT grammar (by its suffix)."""
    return str(spec).lower().endswith(".dot")


def load_grammar_arg(spec: str | Path) -> Grammar:
    """The compiled grammar ``spec`` names: a shipped name, a ``.rg`` path or a ``.dot`` file.

    Raises :class:`~rgdsl.diag.GrammarError` (with ``.diagnostics``) when it does not compile
    or import, and :class:`~rgdsl.diag.ConfigError` when ``spec`` is neither a file nor a
    shipped grammar.
    """
    if is_dot(spec):
        from rgdsl.lang.dot import load_dot

        return load_dot(spec)
    from rgdsl.lang import load_grammar

    return load_grammar(spec)


def check_grammar_file(path: str | Path) -> FileReport:
    """Every diagnostic of the grammar file ``path`` (``.rg`` or ``.dot``) and, when it
    compiles, its grammar; an unreadable or undecodable file is a diagnostic too."""
    from rgdsl.diag.render import FileReport

    path = str(path)
    if is_dot(path):
        from rgdsl.lang.dot import import_dot, read_dot

        text, diags = read_dot(path)
        grammar = None
        if text is not None:
            grammar, diags = import_dot(text, path=path)
        return FileReport(path, diags, grammar, text)
    from rgdsl.lang.compile import compile_source, read_source

    text, diags = read_source(path)
    grammar = None
    if text is not None:
        grammar, diags = compile_source(text, path=path)
    return FileReport(path, diags, grammar, text)


def grammar_of_design(design: Design, explicit: str | None) -> Grammar:
    """The grammar to replay ``design`` with.

    A design file names its grammar and, since design-file version 2, records the file it was
    read from (absolute path and SHA-256 of its text). The lookup tries, in order:
    ``explicit`` (``--grammar``) when given; the recorded file, if it compiles to the recorded
    content hash (the text digest is there for people and tools that compare files without
    compiling them); a file of the same name beside the design file (the two were moved
    together); the shipped grammar of that name. When none fits, the ConfigError says what
    was tried and names ``--grammar``.
    """
    from rgdsl.resources import list_shipped

    if explicit is not None:
        return load_grammar_arg(explicit)
    name, wanted = design.derivation.grammar_name, design.derivation.grammar_hash
    tried: list[str] = []
    candidates: list[Path] = []
    if design.grammar_source is not None:
        recorded = Path(design.grammar_source.path)
        candidates.append(recorded)
        candidates.append(Path(design.path).resolve().parent / recorded.name)
    for path in dict.fromkeys(candidates):  # the same path once
        found = _try_file(path, wanted, tried)
        if found is not None:
            return found
    if name in list_shipped("grammars"):
        grammar = load_grammar_arg(name)
        if grammar.content_hash == wanted or not tried:
            return grammar  # a changed shipped grammar: load_design says so (and --force)
        tried.append(f"the shipped grammar {name!r} (another content hash)")
    looked = "; ".join(tried) if tried else "the file records no grammar path (version 1)"
    raise ConfigError(
        f"{design.path}: cannot find grammar {name!r} (content hash {wanted[:12]}) that the "
        f"design was derived with ({looked}), and no shipped grammar has that name. Pass it "
        f"with --grammar FILE.rg (add --force to replay against a changed grammar)."
    )


def _try_file(path: Path, wanted: str, tried: list[str]) -> Grammar | None:
    try:
        text = path.read_bytes()
    except OSError:
        tried.append(f"{path}: not found")
        return None
    try:
        grammar = load_grammar_arg(str(path))
    except RgError:
        tried.append(f"{path}: does not compile")
        return None
    if grammar.content_hash != wanted:
        digest = hashlib.sha256(text).hexdigest()[:12]
        tried.append(f"{path}: changed since (text digest now {digest}, another content hash)")
        return None
    return grammar
