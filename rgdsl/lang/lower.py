"""Syntax tree → compiled :class:`~rgdsl.derive.grammar.Grammar`, collecting every error.

Lowering resolves names (symbols, component types, rule-local node names), converts values to
SI (:mod:`rgdsl.lang.values`) and builds the frozen rule records of :mod:`rgdsl.derive.rule`.
It never stops at the first problem: each bad declaration or statement adds a diagnostic and
is skipped, and the grammar is returned only when no error was found.

Canonical form (shared with the DOT importer, so both give ``==`` grammars)
--------------------------------------------------------------------------
- ``symbols``: nonterminal node symbols, nonterminal edge symbols, terminal node symbols,
  terminal edge symbols; each group sorted by name (declaration order does not matter).
- LHS nodes in order of first appearance in the ``lhs`` block (edge endpoints included);
  RHS nodes: kept nodes first, in LHS order, then created nodes in order of first appearance
  in the ``rhs`` block. Edge indices refer to those orders; edges keep statement order.
- ``n: SYMBOL`` on the right gives ``NodeLabel(SYMBOL)`` (a terminal symbol: default
  attributes); ``n: TYPE`` the type's full label; a bare ``n`` leaves a kept node's label
  (``None``); ``n { ... }`` without a target sets ``RhsNode.overrides``.
- ``a -> b: T mirrored`` is two consecutive edges, the second with ``mirror=True``; an edge
  without a target is the anonymous connector ``EdgeLabel(None)``.
- All numbers are floats in SI units; a rotation by 0 has the default axis ``(0, 0, 1)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.grammar import ComponentType, Grammar, Symbol
from rgdsl.derive.rule import (
    EdgeLabel,
    NodeLabel,
    Rule,
)
from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lang import ast
from rgdsl.lang.values import EDGE_ONLY_ATTRS, JOINT_ATTRS, LINK_ATTRS, convert, did_you_mean

__all__ = [
    "DEFAULT_MAX_STEPS",
    "LANGUAGE_VERSIONS",
    "MAX_STEPS_LIMIT",
    "LowerResult",
    "canonical_symbols",
    "lower",
    "resolve_types",
]

DEFAULT_MAX_STEPS = 40
#: The largest ``max_steps`` a grammar may declare (RG127). The paper derives 40 steps; the
#: limit bounds the work a derivation or a count is allowed to plan for.
MAX_STEPS_LIMIT = 10_000
LANGUAGE_VERSIONS = ("1",)

Kind = Literal["node", "edge"]


def canonical_symbols(symbols: list[Symbol] | tuple[Symbol, ...]) -> tuple[Symbol, ...]:
    """Symbols in the canonical order described in the module docstring."""
    return tuple(sorted(symbols, key=lambda s: (s.terminal, s.kind != "node", s.name)))


@dataclass
class LowerResult:
    """What lowering produced: the grammar (``None`` on error) and what the analyses need."""

    grammar: Grammar | None
    diagnostics: list[Diagnostic]
    used_symbols: set[str] = field(default_factory=set)
    used_types: set[str] = field(default_factory=set)
    symbol_spans: dict[str, Span | None] = field(default_factory=dict)
    type_spans: dict[str, Span | None] = field(default_factory=dict)


def _shown(text: str, limit: int = 24) -> str:
    """``text`` as quoted in a message: a 5,000-digit number is not repeated in full."""
    return text if len(text) <= limit else f"{text[: limit - 8]}...{text[-5:]} ({len(text)} chars)"


def _value_span(span: Span | None, text: str) -> Span | None:
    """The span of the last token ``text`` of a statement spanning ``span`` (for the caret)."""
    if span is None or span.end_line is None or span.end_column is None:
        return span
    start = span.end_column - len(text)
    if start < 1:
        return span
    return Span(span.path, span.end_line, start, span.end_line, span.end_column)


def _err(code: str, message: str, span: Span | None, help: str | None = None) -> Diagnostic:
    return Diagnostic(code, Severity.ERROR, message, span, help=help)


def _warn(code: str, message: str, span: Span | None, help: str | None = None) -> Diagnostic:
    return Diagnostic(code, Severity.WARNING, message, span, help=help)


class _Lowering:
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
        self.diags.append(_err(code, message, span, help))

    def warn(self, code: str, message: str, span: Span | None, help: str | None = None) -> None:
        self.diags.append(_warn(code, message, span, help))

    def _file_start(self) -> Span:
        return Span(self.path, 1, 1)

    # ---- header ------------------------------------------------------------------------
    def header(self) -> tuple[str | None, str | None, int, str]:
        items = self.module.items
        version = "1"
        pragmas = [i for i in items if isinstance(i, ast.Pragma)]
        if not pragmas:
            self.error(
                "RG120",
                "missing version pragma: a .rg file starts with `rg 1`",
                items[0].span if items else self._file_start(),
                "add `rg 1` as the first line",
            )
        else:
            first = pragmas[0]
            if items[0] is not first:
                self.error(
                    "RG121",
                    "the version pragma must be the first statement of the file",
                    first.span,
                    "move `rg 1` to the top",
                )
            for extra in pragmas[1:]:
                self.error("RG125", "the version pragma is given twice", extra.span)
            if first.version not in LANGUAGE_VERSIONS:
                self.error(
                    "RG122",
                    f"unsupported language version '{_shown(first.version)}'",
                    first.span,
                    f"this rgdsl reads version {', '.join(LANGUAGE_VERSIONS)}",
                )
            version = first.version
        name = self._single(items, ast.GrammarDecl, "grammar", "RG123", "`grammar NAME`")
        start = self._single(items, ast.StartDecl, "start", "RG124", "`start SYMBOL`")
        steps = self._single(items, ast.MaxStepsDecl, "max_steps", None, "")
        max_steps = DEFAULT_MAX_STEPS
        if isinstance(steps, ast.MaxStepsDecl):
            text = steps.text
            where = _value_span(steps.span, text)
            digits = text
            if not digits.isdigit() or not digits.strip("0"):
                self.error(
                    "RG126",
                    f"max_steps must be a positive whole number, not {_shown(text)}",
                    where,
                    "e.g. `max_steps 40`",
                )
            elif len(digits.lstrip("0")) > len(str(MAX_STEPS_LIMIT)) or int(digits) > (
                MAX_STEPS_LIMIT
            ):
                # the length test comes first: int() of thousands of digits is refused by Python
                self.error(
                    "RG127",
                    f"max_steps {_shown(text)} is above the limit of {MAX_STEPS_LIMIT} steps",
                    where,
                    f"use at most `max_steps {MAX_STEPS_LIMIT}` (the paper's grammars use 40)",
                )
            else:
                max_steps = int(digits)
        return (
            name.name.text if isinstance(name, ast.GrammarDecl) else None,
            start.symbol.text if isinstance(start, ast.StartDecl) else None,
            max_steps,
            version,
        )

    def _single(
        self, items: tuple[ast.Item, ...], cls: type, word: str, code: str | None, form: str
    ) -> ast.Item | None:
        found = [i for i in items if isinstance(i, cls)]
        if not found:
            if code is not None:
                self.error(code, f"missing {form} statement", self._file_start(), f"add {form}")
            return None
        for extra in found[1:]:
            self.error(
                "RG125",
                f"'{word}' is given twice",
                extra.span,
                f"first given at {found[0].span}" if found[0].span else None,
            )
        return found[0]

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
                    _err(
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


def lower(module: ast.Module, *, path: str = "<string>", text: str | None = None) -> LowerResult:
    """Compile a parsed module; the grammar is ``None`` when any error was found.

    Parameters
    ----------
    module:
        The syntax tree from :func:`rgdsl.lang.parse.parse_text`.
    path, text:
        Recorded on the grammar (``source_path``/``source_text``) for messages and provenance.
    """
    from rgdsl.lang.lower_rule import lower_refine, lower_rule_block

    env = _Lowering(module, path)
    name, start, max_steps, version = env.header()
    env.declare()
    for type_name in env.type_decls:
        env.component(type_name)
    start_decl = next((i for i in module.items if isinstance(i, ast.StartDecl)), None)
    env.start_symbol(start, start_decl)
    rules: list[Rule] = []
    seen: set[str] = set()
    ok = True
    for item in module.items:
        if isinstance(item, ast.RuleBlock):
            rule = lower_rule_block(env, item)
        elif isinstance(item, ast.RuleRefine):
            rule = lower_refine(env, item)
        else:
            continue
        if rule is None:
            ok = False
        elif rule.name not in seen:
            seen.add(rule.name)
            rules.append(rule)
    result = LowerResult(
        None,
        env.diags,
        used_symbols=env.used_symbols,
        used_types=env.used_types,
        symbol_spans={s.name: s.span for s in env.symbols.values()},
        type_spans={t: d.name.span for t, d in env.type_decls.items()},
    )
    if not ok or any(d.is_error for d in env.diags) or name is None or start is None:
        return result
    result.grammar = Grammar(
        name=name,
        start=start,
        max_steps=max_steps,
        symbols=canonical_symbols(list(env.symbols.values())),
        rules=tuple(rules),
        types=tuple(t for t in env.types.values() if t is not None),
        version=version,
        source_path=path,
        source_text=text,
    )
    return result


def resolve_types(module: ast.Module, *, path: str = "<string>") -> dict[str, ComponentType | None]:
    """Every component type of ``module`` resolved through its ``from`` chain (``None`` for a
    type that has errors), even when other parts of the file do not compile.

    Editors need a type's effective attributes while the rest of the grammar is broken, which
    :func:`lower` cannot give since it returns no grammar then.
    """
    env = _Lowering(module, path)
    env.declare()
    return {name: env.component(name) for name in env.type_decls}
