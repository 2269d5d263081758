"""Where every name of a ``.rg`` file is defined and used, read off its syntax tree.

Navigation, rename, hover and the outline all ask the same questions (what is under the
cursor, where is it declared, where else is it written), so the answers are computed once per
parse. Names live in four namespaces, as in the compiler: symbols and component types share
one (RG207), rules have their own, and each rule has its own node names and edge names
(``as NAME``). A name in a position that takes a symbol or a type is resolved the way
:mod:`rgdsl.lang.lower` resolves it (a type if one has that name, else a symbol); a name that
is neither is kept as ``unknown`` so its uses can still be found.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from typing import Literal

from rgdsl.diag import Span
from rgdsl.lang import ast

__all__ = ["Index", "Ref", "RuleInfo", "SymbolInfo", "TypeInfo", "build_index"]

RefKind = Literal["symbol", "type", "rule", "node", "edge_name", "unknown"]


@dataclass(frozen=True)
class Ref:
    """One occurrence of a name: what it names, where, and whether it declares it.

    ``scope`` is the rule name for rule-local names (nodes, edge names), else ``None``;
    ``role`` says where it stands (``"decl"``, ``"type_symbol"``, ``"from"``, ``"start"``,
    ``"lhs"``, ``"rhs"``, ``"refine_source"``, ``"refine_target"``).
    """

    kind: RefKind
    name: str
    span: Span
    definition: bool = False
    scope: str | None = None
    role: str = ""

    @property
    def key(self) -> tuple[str, str, str | None]:
        """Occurrences with equal keys name the same thing (symbols and types share one)."""
        kind = "global" if self.kind in ("symbol", "type", "unknown") else self.kind
        return (kind, self.name, self.scope)


@dataclass(frozen=True)
class SymbolInfo:
    name: str
    kind: Literal["node", "edge"]
    terminal: bool
    span: Span | None


@dataclass(frozen=True)
class TypeInfo:
    name: str
    decl: ast.TypeDecl

    @property
    def kind(self) -> Literal["link", "joint"]:
        return self.decl.kind


@dataclass(frozen=True)
class RuleInfo:
    """A rule as written; ``index`` is its position among the compiled rules (the number the
    original's rule-index sequences use), ``None`` for a second rule of the same name."""

    name: str
    index: int | None
    item: ast.RuleBlock | ast.RuleRefine


@dataclass(frozen=True)
class Index:
    refs: tuple[Ref, ...]
    symbols: dict[str, SymbolInfo] = field(default_factory=dict)
    types: dict[str, TypeInfo] = field(default_factory=dict)
    rules: tuple[RuleInfo, ...] = ()
    _starts: tuple[tuple[int, int], ...] = field(default=(), repr=False)

    def at(self, line: int, column: int) -> Ref | None:
        """The occurrence under a 1-based (line, column); the column just past a name counts,
        so a cursor at the end of a word still finds it."""
        i = bisect.bisect_right(self._starts, (line, column))
        for ref in self.refs[max(0, i - 2) : i][::-1]:
            s = ref.span
            if s.line == line and s.column <= column <= (s.end_column or s.column):
                return ref
        return None

    def occurrences(self, ref: Ref) -> list[Ref]:
        return [r for r in self.refs if r.key == ref.key]

    def definition(self, ref: Ref) -> Ref | None:
        """The declaring occurrence (the first for rule-local names, which have no
        declaration of their own)."""
        same = self.occurrences(ref)
        return next((r for r in same if r.definition), None)

    def rule(self, name: str) -> RuleInfo | None:
        return next((r for r in self.rules if r.name == name), None)

    def names_in(self, scope: str, kind: RefKind) -> list[str]:
        """Local names of one kind in a rule, in order of first appearance."""
        seen: dict[str, None] = {}
        for r in self.refs:
            if r.scope == scope and r.kind == kind:
                seen.setdefault(r.name)
        return list(seen)


class _Builder:
    def __init__(self, module: ast.Module) -> None:
        self.module = module
        self.refs: list[Ref] = []
        self.symbols: dict[str, SymbolInfo] = {}
        self.types: dict[str, TypeInfo] = {}

    def add(self, kind: RefKind, name: ast.Name | None, **kw: object) -> None:
        if name is not None and name.span is not None:
            self.refs.append(Ref(kind, name.text, name.span, **kw))  # type: ignore[arg-type]

    def resolve(self, name: str) -> RefKind:
        if name in self.types:
            return "type"
        return "symbol" if name in self.symbols else "unknown"

    def build(self) -> Index:
        items = self.module.items
        for item in items:  # declarations first: uses may come before them
            if isinstance(item, ast.SymbolDecl):
                for n in item.names:
                    self.symbols.setdefault(
                        n.text, SymbolInfo(n.text, item.kind, item.terminal, n.span)
                    )
            elif isinstance(item, ast.TypeDecl):
                self.types.setdefault(item.name.text, TypeInfo(item.name.text, item))
        rules: list[RuleInfo] = []
        seen_rules: set[str] = set()
        for item in items:
            if isinstance(item, ast.SymbolDecl):
                for n in item.names:
                    self.add("symbol", n, definition=True, role="decl")
            elif isinstance(item, ast.TypeDecl):
                self.add("type", item.name, definition=True, role="decl")
                if item.symbol is not None:
                    self.add(self.resolve(item.symbol.text), item.symbol, role="type_symbol")
                if item.base is not None:
                    self.add(self.resolve(item.base.text), item.base, role="from")
            elif isinstance(item, ast.StartDecl):
                self.add(self.resolve(item.symbol.text), item.symbol, role="start")
            elif isinstance(item, (ast.RuleBlock, ast.RuleRefine)):
                first = item.name.text not in seen_rules
                index = len(seen_rules) if first else None
                seen_rules.add(item.name.text)
                rules.append(RuleInfo(item.name.text, index, item))
                self.add("rule", item.name, definition=first, role="decl")
                if isinstance(item, ast.RuleRefine):
                    self.add(self.resolve(item.source.text), item.source, role="refine_source")
                    self.add(self.resolve(item.target.text), item.target, role="refine_target")
                else:
                    self._rule_block(item)
        refs = sorted(self.refs, key=lambda r: (r.span.line, r.span.column))
        return Index(
            tuple(refs),
            self.symbols,
            self.types,
            tuple(rules),
            tuple((r.span.line, r.span.column) for r in refs),
        )

    def _rule_block(self, rule: ast.RuleBlock) -> None:
        scope = rule.name.text
        seen_nodes: set[str] = set()
        seen_edges: set[str] = set()

        def local(kind: RefKind, name: ast.Name | None, seen: set[str], role: str) -> None:
            if name is None:
                return
            first = name.text not in seen
            seen.add(name.text)
            self.add(kind, name, definition=first, scope=scope, role=role)

        for block in (rule.lhs, rule.rhs):
            for stmt in block.stmts:
                if isinstance(stmt, ast.NodeStmt):
                    local("node", stmt.name, seen_nodes, block.side)
                    if stmt.target is not None:
                        self.add(self.resolve(stmt.target.text), stmt.target, role=block.side)
                else:
                    local("node", stmt.source, seen_nodes, block.side)
                    local("node", stmt.target, seen_nodes, block.side)
                    if stmt.label is not None:
                        self.add(self.resolve(stmt.label.text), stmt.label, role=block.side)
                    local("edge_name", stmt.alias, seen_edges, block.side)


def build_index(module: ast.Module) -> Index:
    """The index of a parsed module."""
    return _Builder(module).build()
