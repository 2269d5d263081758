"""Finding where a rule's left-hand side occurs in a design graph (docs/compatibility.md §1.4–§1.5).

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
    "HostIndex",
    "Match",
    "applicable_matches",
    "applicable_rules",
    "first_applicable_match",
    "host_index",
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
        self.deleted = rule.deleted
        self.node_symbols = {p.symbol for p in rule.lhs_nodes if p.symbol is not None}
        self.edge_symbols = {pe.symbol for pe in rule.lhs_edges if pe.symbol is not None}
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


def _plan(rule: Rule) -> _Plan:
    return rule.derived(_Plan)


def _anchor(plan: _Plan, i: int) -> PatternEdge | None:
    """A pattern edge joining LHS node ``i`` to an earlier (already assigned) LHS node."""
    for pe in plan.checks[i]:
        if pe.source != pe.target:
            return pe
    return None


_ANY = object()


class HostIndex:
    """Per-graph lookups shared by all rules' match searches on one host graph.

    ``by_symbol[s]``: host nodes with symbol ``s``, sorted. ``sources[s]`` / ``targets[s]``:
    host nodes with an outgoing / incoming edge of symbol ``s`` (key ``_ANY``: any edge).
    Build it once per state with :func:`host_index` when querying many rules.
    """

    __slots__ = ("by_symbol", "sources", "targets")

    def __init__(self, G: nx.MultiDiGraph) -> None:
        by_symbol: dict[str, list[int]] = {}
        for v, data in G._node.items():
            by_symbol.setdefault(data["label"].symbol, []).append(v)
        for lst in by_symbol.values():
            lst.sort()
        sources: dict[object, set[int]] = {_ANY: set()}
        targets: dict[object, set[int]] = {_ANY: set()}
        for u, nbrs in G._succ.items():
            for v, keyed in nbrs.items():
                for d in keyed.values():
                    sym = d["label"].symbol
                    sources.setdefault(sym, set()).add(u)
                    targets.setdefault(sym, set()).add(v)
                sources[_ANY].add(u)
                targets[_ANY].add(v)
        self.by_symbol = by_symbol
        self.sources = sources
        self.targets = targets

    def could_match(self, plan: _Plan) -> bool:
        """Cheap necessary condition: every symbol the pattern needs occurs in the host."""
        return all(s in self.by_symbol for s in plan.node_symbols) and all(
            s in self.sources for s in plan.edge_symbols
        )


def host_index(G: nx.MultiDiGraph) -> HostIndex:
    """The :class:`HostIndex` of ``G`` (valid until ``G`` is modified)."""
    return HostIndex(G)


def _candidates(
    G: nx.MultiDiGraph, plan: _Plan, i: int, assigned: list[int], index: HostIndex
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
    cand: list[int] | None = index.by_symbol.get(symbol, []) if symbol is not None else None
    for pe, outgoing in plan.ahead[i]:
        # Prefilter: the node needs some edge in that direction that satisfies ``pe``.
        table = index.sources if outgoing else index.targets
        ends = table.get(_ANY if pe.symbol is None else pe.symbol, set())
        cand = sorted(ends) if cand is None else [v for v in cand if v in ends]
    return list(range(len(G))) if cand is None else cand


def iter_matches(
    rule: Rule, G: nx.MultiDiGraph, *, index: HostIndex | None = None
) -> Iterator[Match]:
    """Lazily yield every match of ``rule`` in ``G`` in lexicographic order (see module doc).

    The dangling condition is *not* checked here; use :func:`applicable_matches`. ``index``
    (from :func:`host_index`) saves rebuilding the host lookups for every rule.
    """
    plan = _plan(rule)
    n = len(rule.lhs_nodes)
    if n == 0 or len(G) == 0:
        return
    if index is None:
        index = HostIndex(G)
    if not index.could_match(plan):
        return
    if n == 1 and not rule.lhs_edges:
        # Fast path for single-node rules (most refinements): every candidate is a match.
        symbol = plan.symbols[0]
        for v in index.by_symbol.get(symbol, ()) if symbol is not None else range(len(G)):
            yield Match((v,), ())
        return
    assigned = [-1] * n
    used: set[int] = set()

    def extend(i: int) -> Iterator[Match]:
        for v in _candidates(G, plan, i, assigned, index):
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
    deleted = _plan(rule).deleted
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


def applicable_matches(
    rule: Rule, G: nx.MultiDiGraph, *, index: HostIndex | None = None
) -> list[Match]:
    """All matches that pass the dangling condition, in :func:`iter_matches` order."""
    return [m for m in iter_matches(rule, G, index=index) if is_applicable(rule, G, m)]


def first_applicable_match(
    rule: Rule, G: nx.MultiDiGraph, *, index: HostIndex | None = None
) -> Match | None:
    """``applicable_matches(rule, G)[0]`` without computing the others (or ``None``)."""
    for m in iter_matches(rule, G, index=index):
        if is_applicable(rule, G, m):
            return m
    return None


def applicable_rules(grammar: Grammar, G: nx.MultiDiGraph) -> list[int]:
    """Indices (in rule order) of the rules with at least one applicable match in ``G``.

    This is the original's action set at a search state.
    """
    index = HostIndex(G)
    return [
        i
        for i, r in enumerate(grammar.rules)
        if first_applicable_match(r, G, index=index) is not None
    ]
