"""One compile of one document: everything the editor features read, computed together.

The diagnostics come from :func:`rgdsl.lang.compile.compile_tree`, the pipeline ``rgc
check`` runs, so an editor and CI always report the same codes at the same places. A file
with syntax errors has no syntax tree of its own; :attr:`Analysis.module` is then the tree of
its intact statements (:mod:`rgdsl.lsp.salvage`) and :attr:`Analysis.parsed` is false, so
hover, navigation and completion keep working around the statement being typed, and only
rename (which must see every use) refuses.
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
from rgdsl.lsp.salvage import ChunkCache, salvage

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
    parsed: bool
    lines: LineIndex = field(repr=False, compare=False, default=None)  # type: ignore[assignment]

    def component_types(self) -> dict[str, ComponentType | None]:
        """Each type resolved through ``from`` (computed on demand: hovers only)."""
        if self.module is None:
            return {}
        return resolve_types(self.module, path=self.path)


def analyse_text(
    text: str,
    *,
    path: str,
    version: int | None = None,
    encoding: str = "utf-16",
    cache: ChunkCache | None = None,
) -> Analysis:
    """Compile ``text`` as ``rgc check`` does and index its names (``encoding``: the LSP
    position encoding agreed with the client)."""
    module, grammar, diags = compile_tree(text, path=path)
    parsed = module is not None
    if module is None and not any(d.code in ("RG110", "RG111") for d in diags):
        module = salvage(text, path=path, cache=cache)
    index = build_index(module) if module is not None else None
    lines = LineIndex(text, encoding)
    return Analysis(text, path, version, tuple(diags), module, grammar, index, parsed, lines)
