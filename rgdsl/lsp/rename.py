"""Rename: every occurrence of a name, or a refusal that says why.

A rename is refused when the new name is not an identifier or is a reserved keyword (the
check is the ``NAME`` terminal of ``rg.lark`` itself), or when it clashes: symbols and types
share one namespace, rules have theirs, and node and edge names are per rule. Refusing is the
point: a rename that merged two names would silently change what the grammar means.
"""

from __future__ import annotations

from rgdsl.diag import Span
from rgdsl.lang.syntax import name_pattern
from rgdsl.lsp.index import Index, Ref

__all__ = ["RenameRefused", "rename_spans"]


class RenameRefused(ValueError):
    """The rename would break or merge names; the message says which and why."""


def check_renamable(ref: Ref) -> None:
    if ref.kind == "unknown":
        raise RenameRefused(f"'{ref.name}' is not declared, so there is nothing to rename")


def rename_spans(index: Index, ref: Ref, new: str) -> list[Span]:
    """Spans of every occurrence of ``ref``'s name to rewrite as ``new``."""
    check_renamable(ref)
    if not name_pattern().fullmatch(new):
        raise RenameRefused(
            f"'{new}' is not a valid name: names are [A-Za-z_][A-Za-z0-9_]* and not a "
            "reserved keyword"
        )
    if new == ref.name:
        return []
    if ref.kind in ("symbol", "type"):
        if new in index.symbols or new in index.types:
            what = "symbol" if new in index.symbols else f"{index.types[new].kind} type"
            raise RenameRefused(
                f"'{new}' is already a {what}; symbols and types share one namespace"
            )
    elif ref.kind == "rule":
        if any(r.name == new for r in index.rules):
            raise RenameRefused(f"there is already a rule named '{new}'")
    elif ref.scope is not None and new in index.names_in(ref.scope, ref.kind):
        what = "node" if ref.kind == "node" else "edge name"
        raise RenameRefused(f"rule '{ref.scope}' already has a {what} '{new}'")
    return [r.span for r in index.occurrences(ref)]
