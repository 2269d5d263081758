"""One compile of one document: everything the editor features read, computed together.

The diagnostics come from :func:`rgdsl.lang.compile.compile_source`, the function ``rgc
check`` calls, so an editor and CI always report the same codes at the same places. A file
with syntax errors has no syntax tree; the server then keeps answering navigation and
completion from the last version that parsed (:attr:`Analysis.index` is ``None`` here and the
server falls back).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from rgdsl.derive.grammar import ComponentType, Grammar
from rgdsl.diag import Diagnostic
from rgdsl.lang import ast
from rgdsl.lang.compile import compile_tree
from rgdsl.lang.lower import resolve_types
from rgdsl.lsp.index import Index, build_index
from rgdsl.lsp.positions import LineIndex

__all__ = ["Analysis", "analyse_text"]


@dataclass(frozen=True)
class Analysis:
    text: str
    path: str
    version: int | None
    diagnostics: tuple[Diagnostic, ...]
    module: ast.Module | None
    grammar: Grammar | None
    index: Index | None
    lines: LineIndex = field(repr=False, compare=False, default=None)  # type: ignore[assignment]

    def component_types(self) -> dict[str, ComponentType | None]:
        """Each type resolved through ``from`` (computed on demand: hovers only)."""
        if self.module is None:
            return {}
        return resolve_types(self.module, path=self.path)


def analyse_text(
    text: str, *, path: str, version: int | None = None, encoding: str = "utf-16"
) -> Analysis:
    """Compile ``text`` as ``rgc check`` does and index its names (``encoding``: the LSP
    position encoding agreed with the client)."""
    module, grammar, diags = compile_tree(text, path=path)
    index = build_index(module) if module is not None else None
    return Analysis(
        text, path, version, tuple(diags), module, grammar, index, LineIndex(text, encoding)
    )
