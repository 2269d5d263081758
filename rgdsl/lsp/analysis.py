"""One compile of one document: everything the editor features read, computed together.

The diagnostics come from :func:`rgdsl.lang.compile.compile_tree`, the pipeline ``rgc
check`` runs, so an editor and CI always report the same codes at the same places. A file
with syntax errors has no syntax tree of its own; :attr:`Analysis.module` is then the tree of
its intact statements (:func:`rgdsl.lsp.incremental.salvage`) and :attr:`Analysis.parsed`
is false, so hover, navigation and completion keep working around the statement being
typed, and only rename (which must see every use) refuses.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from rgdsl.derive.grammar import ComponentType, Grammar
from rgdsl.diag import Diagnostic
from rgdsl.lang import ast
from rgdsl.lang.compile import compile_module, compile_tree
from rgdsl.lang.lower import resolve_types
from rgdsl.lsp.incremental import ParseCache, parse_incremental, salvage
from rgdsl.lsp.index import Index, build_index
from rgdsl.lsp.positions import LineIndex

__all__ = ["Analysis", "analyse_text"]


@dataclass(frozen=True)
class Analysis:
    """The compile of one document version; the syntax tree of a broken file and the name
    index are computed on first use, since publishing diagnostics needs neither."""

    text: str
    path: str
    version: int | None
    diagnostics: tuple[Diagnostic, ...]
    grammar: Grammar | None
    parsed: bool
    lines: LineIndex = field(repr=False, compare=False)
    tree: ast.Module | None = field(default=None, repr=False, compare=False)
    trees: ParseCache | None = field(default=None, repr=False, compare=False)

    @cached_property
    def module(self) -> ast.Module | None:
        """The syntax tree: the file's own, or that of its intact statements."""
        if self.tree is not None or self.parsed:
            return self.tree
        if any(d.code in ("RG110", "RG111") for d in self.diagnostics):
            return None
        return salvage(self.text, path=self.path, cache=self.trees)

    @cached_property
    def index(self) -> Index | None:
        module = self.module
        return None if module is None else build_index(module)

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
    trees: ParseCache | None = None,
) -> Analysis:
    """Compile ``text`` as ``rgc check`` does (``encoding``: the LSP position encoding agreed
    with the client). With ``trees``, only the statements that changed since an earlier call
    are parsed again (:mod:`rgdsl.lsp.incremental`)."""
    module = None if trees is None else parse_incremental(text, path=path, cache=trees)
    if module is not None:
        grammar, diags = compile_module(module, text=text, path=path)
    else:  # a syntax error (or no cache): the whole-file parse and its error recovery
        module, grammar, diags = compile_tree(text, path=path)
    return Analysis(
        text,
        path,
        version,
        tuple(diags),
        grammar,
        module is not None,
        LineIndex(text, encoding),
        module,
        trees,
    )
