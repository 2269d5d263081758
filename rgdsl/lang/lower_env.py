"""The lowering environment: what a ``.rg`` file declares, and how names resolve in it.

Shared by the file-level lowering (:mod:`rgdsl.lang.lower`) and the rule lowering
(:mod:`rgdsl.lang.lower_rule`), which both import it, so neither imports the other's
internals. It collects every diagnostic in ``diags`` and never stops at the first one.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Literal

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.grammar import ComponentType, Symbol
from rgdsl.derive.rule import EdgeLabel, NodeLabel
from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lang import ast
from rgdsl.lang.values import EDGE_ONLY_ATTRS, JOINT_ATTRS, LINK_ATTRS, convert, did_you_mean

__all__ = ["Kind", "LowerEnv", "error", "warning"]

Kind = Literal["node", "edge"]


def error(code: str, message: str, span: Span | None, help: str | None = None) -> Diagnostic:
    """An error diagnostic of the lowering stage."""
    return Diagnostic(code, Severity.ERROR, message, span, help=help)


def warning(code: str, message: str, span: Span | None, help: str | None = None) -> Diagnostic:
    """A warning diagnostic of the lowering stage."""
    return Diagnostic(code, Severity.WARNING, message, span, help=help)


class LowerEnv:
    """Declared symbols and component types of one module, and the names used so far."""

    def __init__(self, module: ast.Module, path: str) -> None:
        self.module = module
        self.path = path
        self.diags: list[Diagnostic] = []
        self.symbols: dict[str, Symbol] = {}
        self.type_decls: dict[str, ast.TypeDecl] = {}
        self.types: dict[str, ComponentType | None] = {}
        self.used_symbols: set[str] = set()
        self.used_types: set[str] = set()

    # ---- helpers -----------------------------------------------------------------------
    def error(self, code: str, message: str, span: Span | None, help: str | None = None) -> None:
        self.diags.append(error(code, message, span, help))

    def warn(self, code: str, message: str, span: Span | None, help: str | None = None) -> None:
        self.diags.append(warning(code, message, span, help))

    def _file_start(self) -> Span:
        return Span(self.path, 1, 1)

    # ---- declarations --------------------------------------------------------------------
    def declare(self) -> None:
        taken: dict[str, Span | None] = {}

        def claim(name: ast.Name, what: str) -> bool:
            if name.text in taken:
                first = taken[name.text]
                self.error(
                    "RG207",
                    f"{what} '{name.text}' is declared twice",
                    name.span,
                    f"the name is first used at {first}" if first else None,
                )
                return False
            taken[name.text] = name.span
            return True

        for item in self.module.items:
            if isinstance(item, ast.SymbolDecl):
                for n in item.names:
                    if claim(n, "symbol"):
                        self.symbols[n.text] = Symbol(n.text, item.kind, item.terminal, n.span)
            elif isinstance(item, ast.TypeDecl):
                if claim(item.name, f"{item.kind} type"):
                    self.type_decls[item.name.text] = item
        rule_names: dict[str, Span | None] = {}
        for item in self.module.items:
            if isinstance(item, (ast.RuleBlock, ast.RuleRefine)):
                n = item.name
                if n.text in rule_names:
                    self.error(
                        "RG207",
                        f"rule '{n.text}' is defined twice",
                        n.span,
                        f"first defined at {rule_names[n.text]}; rule names must be unique",
                    )
                else:
                    rule_names[n.text] = n.span

    def start_symbol(self, start: str | None, decl: ast.StartDecl | None) -> None:
        if start is None or decl is None:
            return
        sym = self.symbols.get(start)
        if sym is None:
            self.unknown_symbol(decl.symbol, "node", allow_types=False)
            return
        self.used_symbols.add(start)
        if sym.kind != "node" or sym.terminal:
            what = ("terminal " if sym.terminal else "") + f"{sym.kind} symbol"
            self.error(
                "RG212",
                f"the start symbol must be a nonterminal node symbol; '{start}' is a {what}",
                decl.symbol.span,
            )

    def unknown_symbol(self, name: ast.Name, kind: Kind, *, allow_types: bool) -> None:
        choices = [s for s, v in self.symbols.items() if v.kind == kind]
        if allow_types:
            want = "link" if kind == "node" else "joint"
            choices += [t for t, d in self.type_decls.items() if d.kind == want]
        what = f"{kind} symbol" + (" or type" if allow_types else "")
        self.error(
            "RG201",
            f"unknown {what} '{name.text}'",
            name.span,
            did_you_mean(name.text, choices) or "declare it, e.g. `node NAME` or `edge NAME`",
        )

    # ---- component types ---------------------------------------------------------------
    def component(self, name: str) -> ComponentType | None:
        """The type ``name``, resolved through its ``from`` chain.

        The chain is walked first and built deepest-first, so a chain of thousands of types
        costs no recursion (it used to be a ``RecursionError``). A chain that loops back is
        reported once, at the type where the loop closes (RG210).
        """
        if name in self.types:
            return self.types[name]
        chain: list[str] = []
        on_chain: set[str] = set()
        cur: str | None = name
        while cur is not None and cur not in self.types and cur not in on_chain:
            chain.append(cur)
            on_chain.add(cur)
            decl = self.type_decls[cur]
            base = decl.base.text if decl.base is not None else None
            ok = base in self.type_decls and self.type_decls[base].kind == decl.kind
            cur = base if ok else None
        if cur is not None and cur in on_chain:  # the chain loops back to `cur`
            self.error(
                "RG210",
                f"type '{cur}' inherits from itself (a cycle of `from`)",
                self.type_decls[cur].name.span,
            )
            self.types[cur] = None
        for link in reversed(chain):
            self.types[link] = self._build_component(self.type_decls[link])
        return self.types[name]

    def _build_component(self, decl: ast.TypeDecl) -> ComponentType | None:
        kind: Kind = "node" if decl.kind == "link" else "edge"
        ok = True
        symbol = self._type_symbol(decl, kind)
        ok &= symbol is not None
        base_attrs: LinkAttrs | JointAttrs = LinkAttrs() if kind == "node" else JointAttrs()
        if decl.base is not None:
            base_name = decl.base.text
            if base_name not in self.type_decls:
                same = [t for t, d in self.type_decls.items() if d.kind == decl.kind]
                self.error(
                    "RG210",
                    f"unknown base type '{base_name}'",
                    decl.base.span,
                    did_you_mean(base_name, same) or f"declare `{decl.kind} {base_name} {{...}}`",
                )
                ok = False
            elif self.type_decls[base_name].kind != decl.kind:
                self.error(
                    "RG210",
                    f"{decl.kind} type '{decl.name.text}' cannot inherit from "
                    f"{self.type_decls[base_name].kind} type '{base_name}'",
                    decl.base.span,
                )
                ok = False
            else:
                self.used_types.add(base_name)
                base = self.component(base_name)
                if base is None:
                    ok = False
                else:
                    base_attrs = base.attrs
        schema = LINK_ATTRS if kind == "node" else JOINT_ATTRS
        before = len(self.diags)
        extra_help = None
        for attr in decl.attrs.attrs:
            if attr.key.text in EDGE_ONLY_ATTRS:
                extra_help = attr
        if extra_help is not None:
            self.error(
                "RG202",
                f"'{extra_help.key.text}' belongs to a rule's edge, not to a joint type",
                extra_help.key.span,
                "write it on the edge: `a -> b: TYPE { mirror: true }` or `a -> b: TYPE mirrored`",
            )
            attrs_block = ast.AttrBlock(
                tuple(a for a in decl.attrs.attrs if a.key.text not in EDGE_ONLY_ATTRS)
            )
        else:
            attrs_block = decl.attrs
        values = convert(
            attrs_block, schema, self.diags, what=f"{decl.kind} type '{decl.name.text}'"
        )
        ok &= len(self.diags) == before and extra_help is None
        if not ok or symbol is None:
            return None
        return ComponentType(
            decl.name.text, kind, symbol, base_attrs.with_values(**values), decl.span
        )

    def _type_symbol(self, decl: ast.TypeDecl, kind: Kind) -> str | None:
        terminals = [s for s, v in self.symbols.items() if v.kind == kind and v.terminal]
        if decl.symbol is None:
            if len(terminals) == 1:
                self.used_symbols.add(terminals[0])
                return terminals[0]
            if not terminals:
                self.error(
                    "RG209",
                    f"{decl.kind} type '{decl.name.text}' needs a terminal {kind} symbol, "
                    "and none is declared",
                    decl.name.span,
                    f"declare one: `terminal {kind} {decl.kind}`",
                )
            else:
                self.error(
                    "RG209",
                    f"{decl.kind} type '{decl.name.text}' must name its symbol: several "
                    f"terminal {kind} symbols are declared ({', '.join(terminals)})",
                    decl.name.span,
                    f"write `{decl.kind} {decl.name.text}: {terminals[0]} {{...}}`",
                )
            return None
        name = decl.symbol.text
        sym = self.symbols.get(name)
        if sym is None:
            self.error(
                "RG201",
                f"unknown symbol '{name}'",
                decl.symbol.span,
                did_you_mean(name, terminals) or f"declare it: `terminal {kind} {name}`",
            )
            return None
        self.used_symbols.add(name)
        if sym.kind != kind or not sym.terminal:
            self.error(
                "RG209",
                f"{decl.kind} type '{decl.name.text}' needs a terminal {kind} symbol; "
                f"'{name}' is a {'terminal' if sym.terminal else 'nonterminal'} "
                f"{sym.kind} symbol",
                decl.symbol.span,
            )
            return None
        return name

    # ---- references inside rules -------------------------------------------------------
    def pattern_symbol(
        self, name: ast.Name, kind: Kind, *, label: bool = False
    ) -> tuple[bool, str | None]:
        """A symbol a left-hand node or edge requires (or, ``label``, a right-hand label
        names); ``(ok, symbol)``."""
        text = name.text
        if text in self.type_decls:
            decl = self.type_decls[text]
            comp = self.component(text)
            sym = comp.symbol if comp else ("link" if decl.kind == "link" else "joint")
            self.error(
                "RG215",
                f"a pattern matches symbols, not component types: '{text}' is a {decl.kind} type",
                name.span,
                f"match its symbol instead: `{sym}`",
            )
            return False, None
        sym = self.symbols.get(text)
        if sym is None:
            self.unknown_symbol(name, kind, allow_types=label)
            return False, None
        self.used_symbols.add(text)
        if sym.kind != kind:
            self.error(
                "RG213",
                f"'{text}' is an {sym.kind} symbol, but a {kind} is expected here"
                if sym.kind == "edge"
                else f"'{text}' is a {sym.kind} symbol, but an {kind} is expected here",
                name.span,
            )
            return False, None
        return True, text

    def _component_label(self, name: ast.Name, kind: str) -> ComponentType | None:
        """The component type ``NAME`` names, if it is one of ``kind`` (``link``/``joint``)."""
        decl = self.type_decls[name.text]
        if decl.kind != kind:
            other, needs = ("joint", "a node") if kind == "link" else ("link", "an edge")
            self.error(
                "RG213",
                f"'{name.text}' is a {other} type, but {needs} needs a {kind} type or "
                f"{'node' if kind == 'link' else 'edge'} symbol",
                name.span,
            )
            return None
        self.used_types.add(name.text)
        return self.component(name.text)

    def node_label(self, name: ast.Name) -> NodeLabel | None:
        """The label ``n: NAME`` gives a right-hand node (a symbol or a link type)."""
        if name.text in self.type_decls:
            comp = self._component_label(name, "link")
            if comp is None:
                return None
            assert isinstance(comp.attrs, LinkAttrs)
            return NodeLabel(comp.symbol, comp.attrs, type_name=name.text)
        ok, sym = self.pattern_symbol(name, "node", label=True)
        if not ok or sym is None:
            return None
        return NodeLabel(sym, LinkAttrs()) if self.symbols[sym].terminal else NodeLabel(sym)

    def edge_label(self, name: ast.Name) -> EdgeLabel | None:
        """The label ``a -> b: NAME`` gives a right-hand edge (a symbol or a joint type)."""
        if name.text in self.type_decls:
            comp = self._component_label(name, "joint")
            if comp is None:
                return None
            assert isinstance(comp.attrs, JointAttrs)
            return EdgeLabel(comp.symbol, comp.attrs, type_name=name.text)
        ok, sym = self.pattern_symbol(name, "edge", label=True)
        if not ok or sym is None:
            return None
        return EdgeLabel(sym, JointAttrs()) if self.symbols[sym].terminal else EdgeLabel(sym)

    def with_link_attrs(
        self, label: NodeLabel, attrs: ast.AttrBlock, what: str, span: Span | None
    ) -> NodeLabel | None:
        if label.link is None:
            self.error(
                "RG310",
                f"{what}: attributes need a link type, but '{label.symbol}' is a nonterminal",
                span,
                "give the node a link type: `n: TYPE { ... }`",
            )
            return None
        before = len(self.diags)
        values = convert(attrs, LINK_ATTRS, self.diags, what=what)
        if len(self.diags) != before:
            return None
        return replace(label, link=label.link.with_values(**values))

    def with_joint_attrs(
        self, label: EdgeLabel, attrs: ast.AttrBlock, what: str, span: Span | None
    ) -> EdgeLabel | None:
        before = len(self.diags)
        schema = JOINT_ATTRS if label.joint is not None else {}
        values = convert(attrs, schema, self.diags, what=what, extra=EDGE_ONLY_ATTRS)
        if len(self.diags) != before:
            if label.joint is None and any(a.key.text in JOINT_ATTRS for a in attrs.attrs):
                self.diags[before:] = [
                    error(
                        "RG310",
                        f"{what}: joint attributes need a joint type, but the edge has "
                        + (f"the nonterminal '{label.symbol}'" if label.symbol else "no type"),
                        span,
                        "give the edge a joint type: `a -> b: TYPE { ... }`",
                    )
                ]
            return None
        mirror = bool(values.pop("mirror", label.mirror))
        joint = label.joint.with_values(**values) if label.joint is not None else None
        return replace(label, joint=joint, mirror=mirror)
