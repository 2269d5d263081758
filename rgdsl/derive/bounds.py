"""An admissible lower bound on the rule applications a partial design still needs.

The potential ``Φ`` of a design counts its nonterminal nodes, plus its nonterminal edges that
no node rule can ever delete (:class:`CompletionBound` reads off the grammar which edges a
rule may delete: those its pattern deletes, and those touching a node it deletes, judged by
every label the edge's endpoints may still be relabelled to). Such an edge must be refined by
an edge rule, one step of its own. A complete design has ``Φ = 0``; one rule application
lowers ``Φ`` by at most ``k`` (the nonterminal nodes it deletes or finishes, plus the edges it
re-attaches or refines), and created elements only raise it. So at least ``ceil(Φ / k)`` steps
remain (``k = 1`` for the shipped grammars), and pruning on the bound never removes a
finishable state: the exact counter (:func:`rgdsl.derive.count_designs`) uses it to cut its
state search, and GHS to keep greedy walks from wandering past the depth limit.

Examples
--------
>>> from rgdsl.lang import load_grammar
>>> from rgdsl.derive import initial_graph
>>> bound = CompletionBound(load_grammar("standard"))
>>> bound.per_step
1
>>> bound(initial_graph(bound.grammar))
1
"""

from __future__ import annotations

import networkx as nx

from rgdsl.derive.design import is_complete
from rgdsl.derive.grammar import Grammar

__all__ = ["CompletionBound"]

_ANY = None  # a pattern symbol that matches every label


class CompletionBound:
    """``bound(G)``: a lower bound on the steps that finish ``G`` (module docstring)."""

    def __init__(self, grammar: Grammar) -> None:
        self.grammar = grammar
        terminal = {s.name for s in grammar.symbols if s.kind == "node" and s.terminal}
        relabels: dict[str, set[str]] = {}
        self._deleted_nodes: set[str | None] = set()
        self._deleted_edges: set[tuple[str | None, str | None, str | None]] = set()
        k = 0
        for rule in grammar.rules:
            finished = {
                n.lhs_index
                for n in rule.rhs_nodes
                if n.lhs_index is not None and n.label is not None and n.label.link is not None
            }
            for n in rule.rhs_nodes:
                src = rule.lhs_nodes[n.lhs_index].symbol if n.lhs_index is not None else None
                if src is not None and n.label is not None:
                    relabels.setdefault(src, set()).add(n.label.symbol)
            preserved = {e.name for e in rule.rhs_edges if e.name is not None}
            dropped = [e for e in rule.lhs_edges if e.name is None or e.name not in preserved]
            if rule.kind == "edge":
                k = max(k, len(dropped))
                continue
            removed = sum(
                1
                for i, p in enumerate(rule.lhs_nodes)
                if not (p.symbol is not None and p.symbol in terminal)
                and (i in rule.deleted or i in finished)
            )
            k = max(k, removed + len(rule.lhs_edges) - len(dropped))
            for i in rule.deleted:
                self._deleted_nodes.add(rule.lhs_nodes[i].symbol)
            for e in dropped:
                self._deleted_edges.add(
                    (rule.lhs_nodes[e.source].symbol, rule.lhs_nodes[e.target].symbol, e.symbol)
                )
        self.per_step = k
        self._reach = _closure(relabels)
        self._free: dict[tuple[str, str, str | None], bool] = {}

    def _may_match(self, pattern: str | None, symbol: str) -> bool:
        return pattern is _ANY or pattern in self._reach.get(symbol, {symbol})

    def _is_free(self, source: str, target: str, edge: str | None) -> bool:
        """True when some node rule may delete an edge ``edge`` from ``source`` to ``target``."""
        key = (source, target, edge)
        hit = self._free.get(key)
        if hit is None:
            hit = any(
                self._may_match(p, source) or self._may_match(p, target)
                for p in self._deleted_nodes
            ) or any(
                self._may_match(s, source)
                and self._may_match(t, target)
                and (e is _ANY or e == edge)
                for s, t, e in self._deleted_edges
            )
            self._free[key] = hit
        return hit

    def __call__(self, G: nx.MultiDiGraph) -> float:
        nodes = G._node
        phi = sum(1 for d in nodes.values() if d["label"].link is None)
        for u, nbrs in G._succ.items():
            for v, keyed in nbrs.items():
                for d in keyed.values():
                    label = d["label"]
                    if label.joint is None and not self._is_free(
                        nodes[u]["label"].symbol, nodes[v]["label"].symbol, label.symbol
                    ):
                        phi += 1
        if phi == 0:
            return 0 if is_complete(G) else 1
        if self.per_step == 0:
            return float("inf")
        return -(-phi // self.per_step)


def _closure(relabels: dict[str, set[str]]) -> dict[str, set[str]]:
    """Every symbol each symbol may become, itself included."""
    out: dict[str, set[str]] = {}
    for start in relabels:
        seen, todo = {start}, [start]
        while todo:
            for nxt in relabels.get(todo.pop(), ()):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        out[start] = seen
    return out
