"""Finding the grammar a design file was derived with, for commands that replay it.

A design file names its grammar and, since design-file version 2, records the file it was read
from (absolute path and SHA-256 of its text). The lookup tries, in order: ``--grammar`` when
given; the recorded file, if it compiles to the recorded content hash (the text digest is
there for people and tools that compare files without compiling them); a file of the same
name beside the design file (the two were moved together); the shipped grammar of that name.
When none fits, the error says what was tried and names ``--grammar``.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from rgdsl.derive.designfile import Design
from rgdsl.derive.grammar import Grammar
from rgdsl.diag import ConfigError, RgError

__all__ = ["grammar_of_design"]


def grammar_of_design(design: Design, explicit: str | None) -> Grammar:
    """The grammar to replay ``design`` with (see the module docstring for the order)."""
    from rgdsl.cli.cmd_derive import load_grammar_arg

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
    from rgdsl.cli.cmd_derive import load_grammar_arg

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
