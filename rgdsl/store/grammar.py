"""The grammar a results store was searched with, rebuilt from the text the store keeps.

A store records its grammar's source text and content hash, so its designs can be replayed
(``rgc best -o``) even after the grammar file changed or moved; a rebuilt grammar whose hash
differs is refused rather than silently replaying other rules.
"""

from __future__ import annotations

from typing import Any

from rgdsl.diag import StoreError
from rgdsl.store.records import SearchMeta

__all__ = ["grammar_of"]


def grammar_of(meta: SearchMeta, *, where: str = "the store") -> Any:
    """The compiled grammar of ``meta`` (from its stored text, else the shipped name)."""
    candidates = []
    if meta.grammar_text:
        from rgdsl.lang import compile_source

        grammar, _ = compile_source(meta.grammar_text, path=f"<{meta.grammar_name}.rg in store>")
        if grammar is not None:
            candidates.append(grammar)
    try:
        from rgdsl.lang import load_grammar

        candidates.append(load_grammar(meta.grammar_name))
    except Exception:
        pass
    for grammar in candidates:
        if grammar.content_hash == meta.grammar_hash:
            return grammar
    raise StoreError(
        f"{where}: cannot rebuild grammar {meta.grammar_name!r} with content hash "
        f"{meta.grammar_hash[:12]} (the stored text does not compile to it and no shipped "
        f"grammar of that name matches). Replay its designs with the grammar file it was "
        f"searched with."
    )
