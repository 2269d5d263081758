"""Graphviz DOT views of rules, design graphs and derivations (text only; no Graphviz needed).

Rules are drawn GROOVE-style: the left-hand side in ``cluster_L`` and the right-hand side in
``cluster_R``, side by side; kept nodes and preserved edges are black, what the rule deletes is
blue and dashed, what it creates green and bold. Design graphs show each node's index (the
original's node order), symbol and component type, and each edge's order key and label.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import networkx as nx

from rgdsl.derive.derivation import Step, iter_derivation
from rgdsl.derive.design import ordered_edges
from rgdsl.derive.grammar import Grammar
from rgdsl.derive.rule import EdgeLabel, NodeLabel, Rule

__all__ = ["derivation_to_dots", "design_to_dot", "rule_to_dot"]

KEPT = 'color="black"'
DELETED = 'color="blue", fontcolor="blue", style="dashed"'
CREATED = 'color="darkgreen", fontcolor="darkgreen", style="bold"'


def _q(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _node_text(label: NodeLabel | None, symbol: str | None = None) -> str:
    if label is None:
        return symbol or "*"
    text = label.symbol
    if label.type_name:
        text += f" : {label.type_name}"
    if label.link is not None:
        text += f"\n{label.link.shape} {label.link.length:g} m"
    return text


def _edge_text(label: EdgeLabel | None, symbol: str | None = None) -> str:
    if label is None:
        return symbol or ""
    text = label.type_name or label.symbol or ""
    if label.joint is not None:
        j = label.joint
        text += f"\n{j.type}"
        if j.type == "hinge":
            text += " axis [" + " ".join(f"{a:g}" for a in j.axis) + "]"
        if j.rotation_angle:
            text += f"\nrot {math.degrees(j.rotation_angle):g} deg"
    if label.mirror:
        text += " (mirror)"
    return text


def rule_to_dot(rule: Rule) -> str:
    """A rule's two sides, side by side, coloured by kept / deleted / created."""
    kept = set(rule.kept)
    preserved = {e.name for e in rule.rhs_edges if e.label is None and e.name is not None}
    lines = [
        f"digraph {_q(rule.name)} {{",
        "  compound=true; newrank=true; rankdir=LR;",
        "  node [shape=box, fontname=Helvetica]; edge [fontname=Helvetica];",
        f"  label={_q(rule.name)}; labelloc=t;",
    ]
    lines.append('  subgraph cluster_L { label="L";')
    for i, n in enumerate(rule.lhs_nodes):
        style = KEPT if i in kept else DELETED
        lines.append(f"    L{i} [label={_q(n.name + ': ' + (n.symbol or '*'))}, {style}];")
    for e in rule.lhs_edges:
        style = KEPT if e.name in preserved else DELETED
        text = (e.symbol or "") + (f" as {e.name}" if e.name else "")
        lines.append(f"    L{e.source} -> L{e.target} [label={_q(text)}, {style}];")
    lines.append("  }")
    lines.append('  subgraph cluster_R { label="R";')
    for i, n in enumerate(rule.rhs_nodes):
        style = CREATED if n.lhs_index is None else KEPT
        symbol = rule.lhs_nodes[n.lhs_index].symbol if n.lhs_index is not None else None
        text = n.name + ": " + _node_text(n.label, symbol)
        if n.overrides:
            text += "\n" + ", ".join(f"{k}={v}" for k, v in n.overrides)
        lines.append(f"    R{i} [label={_q(text)}, {style}];")
    for e in rule.rhs_edges:
        style = KEPT if e.label is None else CREATED
        text = _edge_text(e.label) + (f" as {e.name}" if e.name else "")
        lines.append(f"    R{e.source} -> R{e.target} [label={_q(text)}, {style}];")
    lines.append("  }")
    if rule.lhs_nodes and rule.rhs_nodes:
        lines.append("  L0 -> R0 [style=invis, ltail=cluster_L, lhead=cluster_R];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def design_to_dot(
    G: nx.MultiDiGraph, *, title: str = "design", highlight: set[int] = frozenset()
) -> str:
    """A design graph; nodes in ``highlight`` (e.g. just created) are drawn green and bold."""
    lines = [
        f"digraph {_q(title)} {{",
        "  node [shape=box, fontname=Helvetica];",
        "  edge [fontname=Helvetica];",
        f"  label={_q(title)}; labelloc=t;",
    ]
    for v in range(len(G)):
        label: NodeLabel = G.nodes[v]["label"]
        style = "" if label.is_terminal else ', style="rounded,dashed"'
        if v in highlight:
            style = ", " + CREATED
        text = f"{v}: " + _node_text(label)
        lines.append(f"  n{v} [label={_q(text)}{style}];")
    for u, v, k, label in ordered_edges(G):
        style = "" if label.is_terminal else ', style="dashed"'
        lines.append(f"  n{u} -> n{v} [label={_q(f'{k}: ' + _edge_text(label))}{style}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def derivation_to_dots(grammar: Grammar, steps: list[Step]) -> Iterator[str]:
    """One DOT picture per state: the start graph, then the graph after every step."""
    from rgdsl.derive.design import initial_graph

    yield design_to_dot(initial_graph(grammar), title="step 0: start")
    for number, step, match, G in iter_derivation(grammar, steps):
        created = {v for v in G if G.nodes[v].get("step") == number}
        title = f"step {number}: {step.rule} at nodes {list(match.nodes)}"
        yield design_to_dot(G, title=title, highlight=created)
