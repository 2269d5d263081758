"""Design graphs: the host graphs that rules rewrite.

A *design graph* is a :class:`networkx.MultiDiGraph` laid out exactly like the original's
``Graph`` so that "first match" means the same thing:

- node ids are ``0 .. n-1`` **in the original's node order** (every rule application
  renumbers them, see :func:`rgdsl.derive.apply_rule`);
- node attribute ``"label"`` is a :class:`~rgdsl.derive.rule.NodeLabel`, ``"name"`` the
  rule-local name the node was created under (display only), and optionally ``"rule"`` and
  ``"step"`` (provenance: the rule and 1-based step that created it);
- edges are keyed by ints ``0 .. m-1`` **in the original's edge order**, renumbered after every
  application; edge attribute ``"label"`` is an :class:`~rgdsl.derive.rule.EdgeLabel`, and
  created edges carry ``"rule"``/``"step"`` provenance too (created nodes also ``"span"``, the
  RHS node's source span, when the grammar was compiled from text).

Iterate edges with :func:`ordered_edges`, never with ``G.edges`` (networkx groups them by
source node, which is not the original's order).
"""

from __future__ import annotations

from collections.abc import Iterable

import networkx as nx

from rgdsl.derive.grammar import Grammar
from rgdsl.derive.rule import EdgeLabel, NodeLabel

__all__ = [
    "EdgeRecord",
    "NodeRecord",
    "assemble",
    "from_records",
    "initial_graph",
    "is_complete",
    "nonterminals",
    "ordered_edges",
]

#: ``(label, name, provenance)`` of one node, in node order.
NodeRecord = tuple[NodeLabel, str, dict]
#: ``(source, target, label)`` of one edge, in edge order.
EdgeRecord = tuple[int, int, EdgeLabel]


def initial_graph(grammar: Grammar) -> nx.MultiDiGraph:
    """The derivation's start: one node labelled with the grammar's start symbol."""
    G = nx.MultiDiGraph()
    G.add_node(0, label=NodeLabel(grammar.start), name=grammar.start)
    return G


def ordered_edges(G: nx.MultiDiGraph) -> list[tuple[int, int, int, EdgeLabel]]:
    """``(source, target, key, label)`` for every edge, in the original's edge order (by key)."""
    edges = [
        (u, v, k, d["label"])
        for u, nbrs in G._succ.items()
        for v, keyed in nbrs.items()
        for k, d in keyed.items()
    ]
    edges.sort(key=lambda e: e[2])
    return edges


def assemble(
    node_attrs: list[dict], edges: Iterable[tuple[int, int, EdgeLabel | dict]]
) -> nx.MultiDiGraph:
    """A design graph from node attribute dicts (node order) and edges (edge order).

    Each edge is ``(source, target, label)`` or ``(source, target, attribute dict)`` (the dict
    holds ``"label"`` and any provenance; it is copied).

    Fills networkx's adjacency dicts directly: rewriting builds thousands of small graphs per
    second, and ``add_node``/``add_edge`` dominated its cost. The result is an ordinary
    :class:`networkx.MultiDiGraph`.
    """
    G = nx.MultiDiGraph()
    n = len(node_attrs)
    G._node.update(enumerate(node_attrs))
    succ: dict[int, dict] = {i: {} for i in range(n)}
    pred: dict[int, dict] = {i: {} for i in range(n)}
    for k, (u, v, data) in enumerate(edges):
        keyed = succ[u].get(v)
        if keyed is None:
            keyed = succ[u][v] = pred[v][u] = {}
        keyed[k] = dict(data) if isinstance(data, dict) else {"label": data}
    G._succ.update(succ)
    G._pred.update(pred)
    return G


def from_records(
    nodes: Iterable[NodeRecord], edges: Iterable[tuple[int, int, EdgeLabel | dict]]
) -> nx.MultiDiGraph:
    """Build a design graph from nodes and edges listed in order (ids and keys = positions).

    An edge is ``(source, target, label)`` or ``(source, target, {"label": ..., provenance})``.
    """
    attrs = [{"label": label, "name": name, **prov} for label, name, prov in nodes]
    edges = list(edges)
    for u, v, _ in edges:
        if not (0 <= u < len(attrs) and 0 <= v < len(attrs)):
            raise ValueError(f"edge {u} -> {v} names a node outside 0..{len(attrs) - 1}")
    return assemble(attrs, edges)


def nonterminals(G: nx.MultiDiGraph) -> tuple[list[int], list[int]]:
    """Node ids and edge keys that still carry a nonterminal (no link / no joint attributes)."""
    nodes = [v for v, label in G.nodes(data="label") if not label.is_terminal]
    edges = sorted(
        k for _, _, k, label in G.edges(keys=True, data="label") if not label.is_terminal
    )
    return nodes, edges


def is_complete(G: nx.MultiDiGraph) -> bool:
    """True when every node is a terminal link and every edge a terminal joint.

    As in the original, terminality is decided by the attributes (shape / joint type), which
    here means "has :class:`LinkAttrs` / :class:`JointAttrs`", not by the symbol's name.
    """
    if not all(d["label"].is_terminal for d in G._node.values()):
        return False
    return all(
        d["label"].is_terminal
        for nbrs in G._succ.values()
        for keyed in nbrs.values()
        for d in keyed.values()
    )
