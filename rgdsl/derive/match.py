"""Finding where a rule's left-hand side occurs in a design graph (original-semantics §1.4–§1.5).

Terms
-----
match
    An injective map from the LHS nodes (in LHS order) to host nodes, such that every LHS node
    with a symbol lands on a host node with that symbol and every LHS edge has at least one host
    edge with the same direction (and symbol, if the pattern edge has one) between the images
    of its endpoints. Each pattern edge then *captures all* parallel host edges that satisfy
    it, listed in edge order.
applicable
    A match passes the dangling condition: no host edge outside the captured ones touches a
    host node that the rule deletes.

Order
-----
:func:`iter_matches` yields matches in lexicographic order of
``(host node of LHS node 0, host node of LHS node 1, ...)``, exactly like the original's
depth-first backtracking over target indices. Since node ids are the original's node indices,
"the first applicable match" is the original's ``applicable_matches[0]``.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import networkx as nx

from rgdsl.derive.grammar import Grammar
from rgdsl.derive.rule import PatternEdge, Rule

__all__ = [
    "Match",
    "applicable_matches",
    "applicable_rules",
    "first_applicable_match",
    "is_applicable",
    "iter_matches",
]


@dataclass(frozen=True)
class Match:
    """Where a rule's LHS sits in a host graph.

    ``nodes[i]`` is the host node of LHS node ``i``; ``edges[j]`` the host edge keys (in edge
    order) captured by LHS edge ``j``.
    """

    nodes: tuple[int, ...]
    edges: tuple[tuple[int, ...], ...]


def _edge_ok(pe: PatternEdge, label: object) -> bool:
    return pe.symbol is None or label.symbol == pe.symbol  # type: ignore[attr-defined]


def _has_edge(G: nx.MultiDiGraph, pe: PatternEdge, u: int, v: int) -> bool:
    """True if some host edge u→v satisfies the pattern edge."""
    adj = G._succ[u].get(v)
    if not adj:
        return False
    return any(_edge_ok(pe, d["label"]) for d in adj.values())


def _captured(G: nx.MultiDiGraph, pe: PatternEdge, u: int, v: int) -> tuple[int, ...]:
    adj = G._succ[u].get(v, {})
    return tuple(sorted(k for k, d in adj.items() if _edge_ok(pe, d["label"])))


class _Plan:
    """Per-rule precomputation: which pattern edges to test when each LHS node is assigned."""

    def __init__(self, rule: Rule) -> None:
        n = len(rule.lhs_nodes)
        self.symbols = tuple(p.symbol for p in rule.lhs_nodes)
        # checks[i]: pattern edges whose later endpoint (in LHS order) is i.
        self.checks: list[list[PatternEdge]] = [[] for _ in range(n)]
        # ahead[i]: pattern edges from i to a later node (used to prefilter candidates).
        self.ahead: list[list[tuple[PatternEdge, bool]]] = [[] for _ in range(n)]
        for pe in rule.lhs_edges:
            later = max(pe.source, pe.target)
            self.checks[later].append(pe)
            if pe.source != pe.target:
                earlier = min(pe.source, pe.target)
                self.ahead[earlier].append((pe, pe.source == earlier))


_PLANS: dict[int, tuple[Rule, _Plan]] = {}


def _plan(rule: Rule) -> _Plan:
    entry = _PLANS.get(id(rule))
    if entry is None or entry[0] is not rule:
        entry = (rule, _Plan(rule))
        _PLANS[id(rule)] = entry
    return entry[1]


def _anchor(plan: _Plan, i: int) -> PatternEdge | None:
    """A pattern edge joining LHS node ``i`` to an earlier (already assigned) LHS node."""
    for pe in plan.checks[i]:
        if pe.source != pe.target:
            return pe
    return None


def _candidates(
    G: nx.MultiDiGraph, plan: _Plan, i: int, assigned: list[int], by_symbol: dict
) -> list[int]:
    """Host nodes LHS node ``i`` may map to, sorted (a superset of the valid ones)."""
    symbol = plan.symbols[i]
    pe = _anchor(plan, i)
    if pe is not None:
        # Follow the edge from the assigned endpoint: a small, exact neighbourhood.
        if pe.target == i:
            cand = sorted(G._succ[assigned[pe.source]])
        else:
            cand = sorted(G._pred[assigned[pe.target]])
        if symbol is not None:
            cand = [v for v in cand if G._node[v]["label"].symbol == symbol]
        return cand
    cand = by_symbol.get(symbol, []) if symbol is not None else list(range(len(G)))
    for pe, outgoing in plan.ahead[i]:
        # Prefilter: the node needs some edge in that direction that satisfies ``pe``.
        cand = [
            v
            for v in cand
            if any(
                _edge_ok(pe, d["label"])
                for nbrs in (G._succ[v] if outgoing else G._pred[v]).values()
                for d in nbrs.values()
            )
        ]
    return cand


def iter_matches(rule: Rule, G: nx.MultiDiGraph) -> Iterator[Match]:
    """Lazily yield every match of ``rule`` in ``G`` in lexicographic order (see module doc).

    The dangling condition is *not* checked here; use :func:`applicable_matches`.
    """
    plan = _plan(rule)
    n = len(rule.lhs_nodes)
    if n == 0 or len(G) == 0:
        return
    by_symbol: dict[str, list[int]] = {}
    for v, data in G._node.items():
        by_symbol.setdefault(data["label"].symbol, []).append(v)
    for lst in by_symbol.values():
        lst.sort()
    assigned = [-1] * n
    used: set[int] = set()

    def extend(i: int) -> Iterator[Match]:
        for v in _candidates(G, plan, i, assigned, by_symbol):
            if v in used:
                continue
            assigned[i] = v
            if all(
                _has_edge(G, pe, assigned[pe.source], assigned[pe.target]) for pe in plan.checks[i]
            ):
                if i + 1 == n:
                    yield Match(
                        tuple(assigned),
                        tuple(
                            _captured(G, pe, assigned[pe.source], assigned[pe.target])
                            for pe in rule.lhs_edges
                        ),
                    )
                else:
                    used.add(v)
                    yield from extend(i + 1)
                    used.discard(v)
            assigned[i] = -1

    yield from extend(0)


def is_applicable(rule: Rule, G: nx.MultiDiGraph, match: Match) -> bool:
    """The dangling condition: deleted host nodes have no edges outside the captured ones."""
    deleted = rule.deleted
    if not deleted:
        return True
    captured = {k for keys in match.edges for k in keys}
    for i in deleted:
        v = match.nodes[i]
        for nbrs in (G._succ[v], G._pred[v]):
            for edges in nbrs.values():
                if any(k not in captured for k in edges):
                    return False
    return True


def applicable_matches(rule: Rule, G: nx.MultiDiGraph) -> list[Match]:
    """All matches that pass the dangling condition, in :func:`iter_matches` order."""
    return [m for m in iter_matches(rule, G) if is_applicable(rule, G, m)]


def first_applicable_match(rule: Rule, G: nx.MultiDiGraph) -> Match | None:
    """``applicable_matches(rule, G)[0]`` without computing the others (or ``None``)."""
    for m in iter_matches(rule, G):
        if is_applicable(rule, G, m):
            return m
    return None


def applicable_rules(grammar: Grammar, G: nx.MultiDiGraph) -> list[int]:
    """Indices (in rule order) of the rules with at least one applicable match in ``G``.

    This is the original's action set at a search state.
    """
    return [i for i, r in enumerate(grammar.rules) if first_applicable_match(r, G) is not None]
