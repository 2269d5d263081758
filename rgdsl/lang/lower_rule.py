"""Lowering of one rule (a ``rule NAME { lhs {...} rhs {...} }`` block or a refinement).

Names resolve through :class:`~rgdsl.lang.lower_env.LowerEnv`; the file-level lowering
(:mod:`rgdsl.lang.lower`) calls this module, and its docstring gives the canonical node and
edge order produced here.
"""

from __future__ import annotations

from dataclasses import replace

from rgdsl.derive.attrs import LINK_FIELDS
from rgdsl.derive.rule import (
    EdgeLabel,
    NodeLabel,
    PatternEdge,
    PatternNode,
    RhsEdge,
    RhsNode,
    Rule,
)
from rgdsl.diag import Span
from rgdsl.lang import ast
from rgdsl.lang.lower_env import LowerEnv
from rgdsl.lang.values import LINK_ATTRS, convert, did_you_mean

__all__ = ["lower_refine", "lower_rule_block"]


def _order(block: ast.Block) -> dict[str, ast.Name]:
    """Local node names in order of first appearance (edge endpoints included)."""
    seen: dict[str, ast.Name] = {}
    for stmt in block.stmts:
        names = (stmt.name,) if isinstance(stmt, ast.NodeStmt) else (stmt.source, stmt.target)
        for n in names:
            seen.setdefault(n.text, n)
    return seen


def _node_stmts(env: LowerEnv, block: ast.Block, rule: str) -> dict[str, ast.NodeStmt]:
    stmts: dict[str, ast.NodeStmt] = {}
    for stmt in block.stmts:
        if isinstance(stmt, ast.NodeStmt):
            name = stmt.name.text
            if name in stmts:
                env.error(
                    "RG302",
                    f"rule '{rule}': node '{name}' is described twice in the {block.side}",
                    stmt.name.span,
                    "describe each node once; edges may mention it any number of times",
                )
                continue
            stmts[name] = stmt
    return stmts


def _lower_lhs(
    env: LowerEnv, block: ast.Block, rule: str
) -> tuple[list[PatternNode], list[PatternEdge], dict[str, int], dict[str, ast.EdgeStmt], bool]:
    ok = True
    order = _order(block)
    index = {name: i for i, name in enumerate(order)}
    stmts = _node_stmts(env, block, rule)
    nodes: list[PatternNode] = []
    for name, first in order.items():
        stmt = stmts.get(name)
        symbol = None
        if stmt is not None:
            if stmt.attrs is not None:
                env.error(
                    "RG303",
                    f"rule '{rule}': a left-hand node cannot carry attributes",
                    stmt.attrs.span,
                    "patterns match by symbol only; set attributes on the right-hand side",
                )
                ok = False
            if stmt.target is not None:
                good, symbol = env.pattern_symbol(stmt.target, "node")
                ok &= good
        span = stmt.span if stmt is not None else first.span
        nodes.append(PatternNode(name, symbol, span))
    edges: list[PatternEdge] = []
    aliases: dict[str, ast.EdgeStmt] = {}
    for stmt in block.stmts:
        if not isinstance(stmt, ast.EdgeStmt):
            continue
        if stmt.attrs is not None or stmt.mirrored:
            env.error(
                "RG303",
                f"rule '{rule}': a left-hand edge cannot carry attributes or `mirrored`",
                (stmt.attrs.span if stmt.attrs is not None else stmt.span),
                "patterns match by symbol only",
            )
            ok = False
        symbol = None
        if stmt.label is not None:
            good, symbol = env.pattern_symbol(stmt.label, "edge")
            ok &= good
        alias = stmt.alias.text if stmt.alias is not None else None
        if alias is not None:
            if alias in aliases:
                env.error(
                    "RG307",
                    f"rule '{rule}': edge name '{alias}' is used twice in the lhs",
                    stmt.alias.span,
                )
                ok = False
            aliases[alias] = stmt
        edges.append(
            PatternEdge(index[stmt.source.text], index[stmt.target.text], symbol, alias, stmt.span)
        )
    if not nodes:
        env.error(
            "RG308",
            f"rule '{rule}': the left-hand side is empty, so the rule has nothing to match",
            block.span,
            "name at least one node, e.g. `lhs { body: body }`",
        )
        ok = False
    return nodes, edges, index, aliases, ok


def _rhs_node(
    env: LowerEnv,
    rule: str,
    name: str,
    stmt: ast.NodeStmt | None,
    lhs_node: PatternNode | None,
    first: ast.Name,
) -> tuple[NodeLabel | None, tuple[tuple[str, object], ...], bool]:
    """Label and overrides of one right-hand node."""
    what = f"rule '{rule}', node '{name}'"
    if stmt is None or (stmt.target is None and stmt.attrs is None):
        if lhs_node is None:
            env.error(
                "RG304",
                f"{what}: a created node needs a symbol or type",
                first.span,
                f"write `{name}: SYMBOL_OR_TYPE` in the rhs",
            )
            return None, (), False
        return None, (), True
    if stmt.target is None:
        assert stmt.attrs is not None
        if lhs_node is None:
            env.error(
                "RG304",
                f"{what}: a created node needs a symbol or type, not only attributes",
                stmt.name.span,
                f"write `{name}: TYPE {{ ... }}`",
            )
            return None, (), False
        if lhs_node.symbol is not None and not env.symbols[lhs_node.symbol].terminal:
            env.error(
                "RG310",
                f"{what}: attributes need a link type, but the node matches the nonterminal "
                f"'{lhs_node.symbol}'",
                stmt.attrs.span,
                f"retype it: `{name}: TYPE {{ ... }}`",
            )
            return None, (), False
        before = len(env.diags)
        values = convert(stmt.attrs, LINK_ATTRS, env.diags, what=what)
        if len(env.diags) != before:
            return None, (), False
        overrides = tuple((f, values[f]) for f in LINK_FIELDS if f in values)
        return None, overrides, True
    label = env.node_label(stmt.target)
    if label is None:
        return None, (), False
    if stmt.attrs is not None:
        label = env.with_link_attrs(label, stmt.attrs, what, stmt.attrs.span)
        if label is None:
            return None, (), False
    return label, (), True


def _rhs_edge(
    env: LowerEnv,
    rule: str,
    stmt: ast.EdgeStmt,
    src: int,
    dst: int,
    lhs_aliases: dict[str, ast.EdgeStmt],
) -> tuple[list[RhsEdge], bool]:
    what = f"rule '{rule}', edge {stmt.source.text} -> {stmt.target.text}"
    alias = stmt.alias.text if stmt.alias is not None else None
    if alias is not None:
        if alias not in lhs_aliases:
            env.error(
                "RG306",
                f"{what}: no left-hand edge is named '{alias}', so there is nothing to preserve",
                stmt.alias.span,
                f"name the matching left-hand edge `... as {alias}`, or drop `as {alias}`",
            )
            return [], False
        if stmt.label is not None or stmt.attrs is not None or stmt.mirrored:
            env.error(
                "RG305",
                f"{what}: a preserved edge (`as {alias}`) keeps the matched edges as they are "
                "and takes no type, attributes or `mirrored`",
                (stmt.label or stmt.alias).span,
                f"write `{stmt.source.text} -> {stmt.target.text} as {alias}`",
            )
            return [], False
        return [RhsEdge(src, dst, None, alias, stmt.span)], True
    if stmt.label is None:
        label: EdgeLabel | None = EdgeLabel(None)
    else:
        label = env.edge_label(stmt.label)
    if label is None:
        return [], False
    if stmt.attrs is not None:
        label = env.with_joint_attrs(label, stmt.attrs, what, stmt.attrs.span)
        if label is None:
            return [], False
    if stmt.mirrored:
        if label.mirror:
            env.error(
                "RG311",
                f"{what}: `mirrored` already flags the second edge as the mirror; "
                "`mirror: true` would mirror both",
                stmt.span,
                "drop `mirror: true`",
            )
            return [], False
        return [
            RhsEdge(src, dst, label, None, stmt.span),
            RhsEdge(src, dst, replace(label, mirror=True), None, stmt.span),
        ], True
    return [RhsEdge(src, dst, label, None, stmt.span)], True


def lower_rule_block(env: LowerEnv, item: ast.RuleBlock) -> Rule | None:
    rule = item.name.text
    lhs_nodes, lhs_edges, lhs_index, lhs_aliases, ok = _lower_lhs(env, item.lhs, rule)
    rhs_order = _order(item.rhs)
    rhs_stmts = _node_stmts(env, item.rhs, rule)
    kept = [n for n in lhs_index if n in rhs_order]
    created = [n for n in rhs_order if n not in lhs_index]
    rhs_index = {name: i for i, name in enumerate([*kept, *created])}
    rhs_nodes: list[RhsNode] = []
    for name in [*kept, *created]:
        stmt = rhs_stmts.get(name)
        lhs_i = lhs_index.get(name)
        lhs_node = lhs_nodes[lhs_i] if lhs_i is not None and lhs_i < len(lhs_nodes) else None
        label, overrides, good = _rhs_node(env, rule, name, stmt, lhs_node, rhs_order[name])
        ok &= good
        span = stmt.span if stmt is not None else rhs_order[name].span
        rhs_nodes.append(RhsNode(name, lhs_i, label, overrides, span))
    rhs_edges: list[RhsEdge] = []
    used_aliases: set[str] = set()
    for stmt in item.rhs.stmts:
        if not isinstance(stmt, ast.EdgeStmt):
            continue
        if stmt.alias is not None:
            if stmt.alias.text in used_aliases:
                env.error(
                    "RG307",
                    f"rule '{rule}': edge name '{stmt.alias.text}' is used twice in the rhs",
                    stmt.alias.span,
                )
                ok = False
                continue
            used_aliases.add(stmt.alias.text)
        src, dst = rhs_index[stmt.source.text], rhs_index[stmt.target.text]
        edges, good = _rhs_edge(env, rule, stmt, src, dst, lhs_aliases)
        ok &= good
        rhs_edges.extend(edges)
    for alias, stmt in lhs_aliases.items():
        if alias not in used_aliases:
            env.warn(
                "RG314",
                f"rule '{rule}': left-hand edge '{alias}' is named but no right-hand edge "
                "preserves it, so the matched edges are deleted",
                stmt.alias.span if stmt.alias else stmt.span,
                f"preserve it with `... as {alias}` on the right, or drop the name",
            )
    if not ok:
        return None
    return Rule(
        rule, tuple(lhs_nodes), tuple(lhs_edges), tuple(rhs_nodes), tuple(rhs_edges), item.span
    )


def lower_refine(env: LowerEnv, item: ast.RuleRefine) -> Rule | None:
    """``rule r: body => body_segment`` (a node rule) or ``rule r: j => hinge`` (an edge rule)."""
    rule = item.name.text
    source = item.source.text
    sym = env.symbols.get(source)
    if sym is None or source in env.type_decls:
        if source in env.type_decls:
            env.pattern_symbol(item.source, "node")  # reports RG215
        else:
            choices = list(env.symbols)
            env.error(
                "RG201",
                f"unknown symbol '{source}'",
                item.source.span,
                did_you_mean(source, choices) or "declare it, e.g. `node NAME` or `edge NAME`",
            )
        return None
    env.used_symbols.add(source)
    span: Span | None = item.span
    if sym.kind == "node":
        label = env.node_label(item.target)
        if label is None:
            return None
        return Rule(
            rule,
            (PatternNode(source, source, item.source.span),),
            (),
            (RhsNode(source, 0, label, (), item.target.span),),
            (),
            span,
        )
    elabel = env.edge_label(item.target)
    if elabel is None:
        return None
    return Rule(
        rule,
        (
            PatternNode("parent", None, item.source.span),
            PatternNode("child", None, item.source.span),
        ),
        (PatternEdge(0, 1, source, None, item.source.span),),
        (
            RhsNode("parent", 0, None, (), item.target.span),
            RhsNode("child", 1, None, (), item.target.span),
        ),
        (RhsEdge(0, 1, elabel, None, item.target.span),),
        span,
    )
