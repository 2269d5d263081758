"""Hover text: what a symbol, a component type, a rule or a rule-local name is.

A symbol shows its kind and the rules that produce and consume it (the same ``produced`` and
``required`` sets the analyses of :mod:`rgdsl.derive.analysis` use). A component type shows every
attribute after its ``from`` chain and defaults, with where each value comes from, and the
mass a link gets. A rule shows its two sides on one line, its index for the original's
rule-index sequences and, when the grammar compiled and the generating-polynomial count
(:mod:`rgdsl.derive.count_dp`) handles it quickly, how many complete designs within
``max_steps`` cannot be derived without it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

from rgdsl.derive.analysis import produced, required
from rgdsl.derive.attrs import LinkAttrs
from rgdsl.derive.grammar import Grammar
from rgdsl.lang import ast
from rgdsl.lsp.analysis import Analysis
from rgdsl.lsp.describe import attr_schema, attribute_rows, rule_text, spec_text
from rgdsl.lsp.index import Index, Ref

__all__ = ["DesignCounts", "hover_text"]

#: A count slower than this (seconds) is not attempted per rule on a hover.
COUNT_BUDGET_S = 0.25
#: Grammars with more rules are not counted on a hover at all: one count of a 376-rule grammar
#: takes ~0.9 s (benchmarks/bench_lsp.py's grammar), against ~20 ms for the shipped ones.
COUNT_MAX_RULES = 100


@dataclass
class DesignCounts:
    """Design counts per grammar, remembered by content hash (one per server)."""

    totals: dict[str, tuple[int | None, str, float]] = field(default_factory=dict)
    without: dict[tuple[str, str], int] = field(default_factory=dict)

    def total(self, grammar: Grammar) -> tuple[int | None, str, float]:
        """``(count, why not, seconds)``: designs within ``max_steps``."""
        key = grammar.content_hash
        if key not in self.totals:
            from rgdsl.derive.count_dp import count_designs_dp
            from rgdsl.diag import RgError

            t0 = time.perf_counter()
            try:
                n: int | None = count_designs_dp(grammar, grammar.max_steps, verify_steps=0).count
                why = ""
            except RgError as err:
                n, why = None, str(err)
            self.totals[key] = (n, why, time.perf_counter() - t0)
        return self.totals[key]

    def needing(self, grammar: Grammar, rule: str) -> tuple[int | None, str]:
        """Designs within ``max_steps`` that no derivation without ``rule`` reaches."""
        if len(grammar.rules) > COUNT_MAX_RULES:
            return None, (
                f"not counted: the grammar has {len(grammar.rules)} rules, and hovers count "
                f"grammars of up to {COUNT_MAX_RULES} (`rgc count` gives the total)"
            )
        total, why, seconds = self.total(grammar)
        if total is None:
            return None, f"not counted: {why}"
        if seconds > COUNT_BUDGET_S:
            return None, (
                f"not counted: one count of this grammar takes {seconds * 1e3:.0f} ms, too slow "
                "for a hover (`rgc count` gives the total)"
            )
        key = (grammar.content_hash, rule)
        if key not in self.without:
            from rgdsl.derive.count_dp import count_designs_dp
            from rgdsl.diag import RgError

            smaller = replace(grammar, rules=tuple(r for r in grammar.rules if r.name != rule))
            try:
                self.without[key] = count_designs_dp(
                    smaller, grammar.max_steps, verify_steps=0
                ).count
            except RgError as err:
                return None, f"not counted without it: {err}"
        return total - self.without[key], f"of {total}"


def _rule_list(names: list[str], index: Index) -> str:
    if not names:
        return "none"
    out = []
    for name in names:
        info = index.rule(name)
        out.append(f"`{name}` ({info.index})" if info and info.index is not None else f"`{name}`")
    return ", ".join(out)


def _symbol(ref: Ref, a: Analysis, index: Index) -> str:
    info = index.symbols[ref.name]
    kind = f"{'terminal' if info.terminal else 'nonterminal'} {info.kind} symbol"
    lines = [f"**{kind}** `{info.name}`"]
    grammar = a.grammar
    if grammar is not None:
        makes = [r.name for r in grammar.rules if info.name in produced(r)]
        needs = [r.name for r in grammar.rules if info.name in required(r)]
    else:  # the file has errors: read the rules as written
        makes, needs = [], []
        for ref2 in index.refs:
            if ref2.key == ref.key and not ref2.definition and ref2.role in ("rhs", "lhs"):
                rule = _enclosing_rule(index, ref2)
                if rule is not None:
                    (makes if ref2.role == "rhs" else needs).append(rule)
            if ref2.role in ("refine_source", "refine_target") and ref2.name == info.name:
                rule = _enclosing_rule(index, ref2)
                if rule is not None:
                    (needs if ref2.role == "refine_source" else makes).append(rule)
        makes, needs = list(dict.fromkeys(makes)), list(dict.fromkeys(needs))
        lines.append("_(the file has errors: rules read as written)_")
    if grammar is not None and info.name == grammar.start:
        lines.append("the start symbol")
    lines.append(f"produced by: {_rule_list(makes, index)}")
    lines.append(f"consumed by: {_rule_list(needs, index)}")
    if info.terminal:
        types = [t.name for t in index.types.values() if _type_symbol(t.decl, index) == info.name]
        lines.append("types: " + (", ".join(f"`{t}`" for t in types) or "none"))
    return "\n\n".join(lines)


def _type_symbol(decl: ast.TypeDecl, index: Index) -> str | None:
    if decl.symbol is not None:
        return decl.symbol.text
    kind = "node" if decl.kind == "link" else "edge"
    terminals = [s.name for s in index.symbols.values() if s.kind == kind and s.terminal]
    return terminals[0] if len(terminals) == 1 else None


def _enclosing_rule(index: Index, ref: Ref) -> str | None:
    for info in index.rules:
        s = info.item.span
        if s is not None and (s.line, s.column) <= (ref.span.line, ref.span.column) <= (
            s.end_line or s.line,
            s.end_column or s.column,
        ):
            return info.name
    return None


def _type(ref: Ref, a: Analysis, index: Index) -> str:
    info = index.types[ref.name]
    decl = info.decl
    chain = [decl]
    while chain[-1].base is not None and chain[-1].base.text in index.types:
        nxt = index.types[chain[-1].base.text].decl
        if nxt in chain:
            break
        chain.append(nxt)
    symbol = _type_symbol(decl, index)
    head = f"**{decl.kind} type** `{decl.name.text}`" + (f": symbol `{symbol}`" if symbol else "")
    if len(chain) > 1:
        head += ", from " + " ← ".join(f"`{d.name.text}`" for d in chain[1:])
    comp = a.component_types().get(decl.name.text)
    if comp is None:
        return head + "\n\nits attributes have errors (see the diagnostics)"
    rows = attribute_rows(decl.kind, chain, comp.attrs)
    table = ["| attribute | value | |", "|---|---|---|"]
    table += [f"| `{n}` | {v} | {o} |" for n, v, o in rows]
    parts = [head, "\n".join(table)]
    if isinstance(comp.attrs, LinkAttrs):
        mass = comp.attrs.mass
        parts.append(
            f"mass: {mass:.6g} kg (length × density; the robot builder renormalises body "
            "links, radius 0.045 m, to share the last body link's mass)"
        )
    return "\n\n".join(parts)


def _rule(ref: Ref, a: Analysis, index: Index, counts: DesignCounts) -> str:
    infos = [r for r in index.rules if r.name == ref.name]
    info = next((r for r in infos if r.index is not None), infos[0])
    head = f"**rule** `{info.name}`"
    head += f" — index {info.index}" if info.index is not None else " (defined twice)"
    parts = [head, f"`{rule_text(a.text, info.item, a.lines)}`"]
    grammar = a.grammar
    if grammar is None:
        parts.append("design count: not counted (the grammar does not compile)")
    else:
        n, why = counts.needing(grammar, info.name)
        if n is None:
            parts.append(f"designs needing it: {why}")
        else:
            parts.append(
                f"designs needing it within {grammar.max_steps} steps: {n} {why} "
                "(complete designs that no derivation without this rule reaches)"
            )
    return "\n\n".join(parts)


def _local(ref: Ref, a: Analysis, index: Index) -> str:
    rule = index.rule(ref.scope or "")
    what = "node" if ref.kind == "node" else "edge name"
    lines = [f"**{what}** `{ref.name}` of rule `{ref.scope}`"]
    if rule is not None and isinstance(rule.item, ast.RuleBlock) and ref.kind == "node":
        sides = {}
        for block in (rule.item.lhs, rule.item.rhs):
            names = set()
            label = None
            for stmt in block.stmts:
                if isinstance(stmt, ast.NodeStmt):
                    names.add(stmt.name.text)
                    if stmt.name.text == ref.name and stmt.target is not None:
                        label = stmt.target.text
                else:
                    names |= {stmt.source.text, stmt.target.text}
            sides[block.side] = (ref.name in names, label)
        on_l, on_r = sides["lhs"][0], sides["rhs"][0]
        fate = "kept" if on_l and on_r else "deleted" if on_l else "created"
        lines.append(fate)
        if sides["lhs"][1]:
            lines.append(f"matches `{sides['lhs'][1]}`")
        if sides["rhs"][1]:
            lines.append(f"becomes `{sides['rhs'][1]}`")
    return "\n\n".join(lines)


def attribute_hover(key: str, owner: str) -> str | None:
    """Hover for an attribute key inside a block of ``owner`` (link/joint/node/edge)."""
    spec = attr_schema(owner).get(key)
    if spec is None:
        return None
    return f"**attribute** `{key}`: {spec_text(key, spec)}"


def hover_text(a: Analysis, index: Index, ref: Ref, counts: DesignCounts) -> str | None:
    """Markdown for the name ``ref``, or ``None`` when there is nothing to say."""
    if ref.kind == "symbol" and ref.name in index.symbols:
        return _symbol(ref, a, index)
    if ref.kind == "type" and ref.name in index.types:
        return _type(ref, a, index)
    if ref.kind == "rule":
        return _rule(ref, a, index, counts)
    if ref.kind in ("node", "edge_name"):
        return _local(ref, a, index)
    if ref.kind == "unknown":
        return f"`{ref.name}` is not declared"
    return None
