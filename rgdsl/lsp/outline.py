"""The document outline: header, symbols, component types and rules, in file order.

Rules carry their index (the number the original's rule-index sequences use) and their
``LHS → RHS`` text, so the outline doubles as a table of the grammar's rules.
"""

from __future__ import annotations

from lsprotocol import types

from rgdsl.lang import ast
from rgdsl.lsp.analysis import Analysis
from rgdsl.lsp.describe import rule_text
from rgdsl.lsp.index import Index

__all__ = ["document_symbols"]

K = types.SymbolKind


def document_symbols(a: Analysis, index: Index) -> list[types.DocumentSymbol]:
    assert a.module is not None
    out: list[types.DocumentSymbol] = []
    rules = {id(r.item): r for r in index.rules}

    def sym(name: str, kind: K, detail: str, whole: object, sel: object) -> types.DocumentSymbol:
        return types.DocumentSymbol(
            name=name,
            kind=kind,
            detail=detail,
            range=a.lines.range(whole),  # type: ignore[arg-type]
            selection_range=a.lines.range(sel),  # type: ignore[arg-type]
        )

    for item in a.module.items:
        if item.span is None:
            continue
        if isinstance(item, ast.GrammarDecl):
            out.append(sym(item.name.text, K.Module, "grammar", item.span, item.name.span))
        elif isinstance(item, ast.SymbolDecl):
            what = f"{'terminal ' if item.terminal else ''}{item.kind} symbol"
            for n in item.names:
                out.append(sym(n.text, K.EnumMember, what, n.span, n.span))
        elif isinstance(item, ast.TypeDecl):
            out.append(sym(item.name.text, K.Class, f"{item.kind} type", item.span, item.name.span))
        elif isinstance(item, (ast.RuleBlock, ast.RuleRefine)):
            info = rules.get(id(item))
            number = f"rule {info.index}: " if info and info.index is not None else "rule: "
            detail = number + rule_text(a.text, item, a.lines)
            out.append(sym(item.name.text, K.Function, detail, item.span, item.name.span))
    return out
