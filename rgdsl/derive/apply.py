"""Applying a rule at a match: the original's rewriting and its exact ordering
(docs/compatibility.md §1.6).

The result lists

- nodes: untouched host nodes (old order), then kept nodes (LHS order), then created nodes
  (RHS order);
- edges: host edges the match did not capture (old order), then the preserved edges (for each
  preserved RHS edge in RHS order, every host edge its LHS edge captured, in edge order,
  re-attached between the RHS endpoints with its own label), then created edges (RHS order).

Node ids and edge keys are renumbered to these positions, so the next match search sees the
same "first" node the original would. A kept node's label becomes its RHS label when the
rule gives one, then the RHS overrides are applied to its link attributes.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import networkx as nx

from rgdsl.derive.design import assemble
from rgdsl.derive.match import Match, is_applicable
from rgdsl.derive.rule import NodeLabel, Rule
from rgdsl.diag import DeriveError

__all__ = ["apply_rule", "rewrite"]


@dataclass(frozen=True)
class _Plan:
    kept: tuple[int, ...]  # LHS indices of kept nodes, LHS order
    kept_rhs: tuple[int, ...]  # their RHS indices
    created: tuple[int, ...]  # RHS indices of created nodes, RHS order
    preserved: tuple[tuple[int, int], ...]  # (RHS edge index, LHS edge index), RHS order
    created_edges: tuple[int, ...]  # RHS edge indices, RHS order


def _make_plan(rule: Rule) -> _Plan:
    kept = rule.kept
    kept_rhs = tuple(rule.rhs_index_of(i) for i in kept)
    created = rule.created
    lhs_by_name = {pe.name: j for j, pe in enumerate(rule.lhs_edges) if pe.name is not None}
    preserved = []
    created_edges = []
    for r, e in enumerate(rule.rhs_edges):
        if e.name is not None and e.name in lhs_by_name:
            preserved.append((r, lhs_by_name[e.name]))
        elif e.label is None:
            raise DeriveError(
                f"rule {rule.name!r}: right-hand edge {e.name or r!r} has no label and no "
                f"left-hand edge of the same name to preserve; give it a symbol or name an "
                f"LHS edge"
            )
        else:
            created_edges.append(r)
    return _Plan(kept, kept_rhs, created, tuple(preserved), tuple(created_edges))


def _plan(rule: Rule) -> _Plan:
    return rule.derived(_make_plan)


def _kept_label(rule: Rule, r: int, old: NodeLabel) -> NodeLabel:
    rhs = rule.rhs_nodes[r]
    label = rhs.label if rhs.label is not None else old
    if rhs.overrides:
        if label.link is None:
            raise DeriveError(
                f"rule {rule.name!r}: node {rhs.name!r} overrides link attributes but is a "
                f"nonterminal {label.symbol!r}; retype it to a link type first"
            )
        label = replace(label, link=label.link.with_values(**dict(rhs.overrides)))
    return label


def apply_rule(
    G: nx.MultiDiGraph, rule: Rule, match: Match, *, step: int | None = None, check: bool = True
) -> nx.MultiDiGraph:
    """Rewrite ``G`` at ``match`` and return the new design graph (``G`` is not modified).

    Parameters
    ----------
    G, rule, match
        The host graph, the rule and one of its matches in ``G``.
    step
        Recorded as provenance (``"step"``) on the nodes the rule creates.
    check
        Refuse a match that breaks the dangling condition (raises :class:`DeriveError`).
    """
    return rewrite(G, rule, match, step=step, check=check)[0]


def rewrite(
    G: nx.MultiDiGraph, rule: Rule, match: Match, *, step: int | None = None, check: bool = True
) -> tuple[nx.MultiDiGraph, list[int]]:
    """:func:`apply_rule`, also returning where each host node went: ``new_id[v]`` is host
    node ``v``'s id in the new graph, ``-1`` for a node the rule deleted. What is known about
    the host's untouched parts (their subtree hashes, say) carries over through it.
    """
    if check and not is_applicable(rule, G, match):
        raise DeriveError(
            f"rule {rule.name!r} cannot apply at nodes {list(match.nodes)}: a node it deletes "
            f"still has other edges (dangling condition); choose one of applicable_matches()"
        )
    plan = _plan(rule)
    nodes = G._node
    matched = set(match.nodes)
    n = len(nodes)
    new_id = [-1] * n
    attrs: list[dict] = []
    for v in range(n):
        if v not in matched:
            new_id[v] = len(attrs)
            attrs.append(dict(nodes[v]))
    rhs_id = [0] * len(rule.rhs_nodes)
    for i, r in zip(plan.kept, plan.kept_rhs, strict=True):
        v = match.nodes[i]
        new_id[v] = rhs_id[r] = len(attrs)
        kept = dict(nodes[v])
        kept["label"] = _kept_label(rule, r, kept["label"])
        attrs.append(kept)
    for r in plan.created:
        rhs = rule.rhs_nodes[r]
        if rhs.label is None:
            raise DeriveError(f"rule {rule.name!r}: created node {rhs.name!r} has no label")
        label = rhs.label
        if rhs.overrides:
            label = _kept_label(rule, r, label)
        rhs_id[r] = len(attrs)
        created = {"label": label, "name": rhs.name, "rule": rule.name}
        if step is not None:
            created["step"] = step
        if rhs.span is not None:
            created["span"] = rhs.span
        attrs.append(created)

    captured = {k for keys in match.edges for k in keys}
    old = sorted(
        (
            (u, v, k, d)
            for u, nbrs in G._succ.items()
            for v, keyed in nbrs.items()
            for k, d in keyed.items()
        ),
        key=lambda e: e[2],
    )
    edges: list[tuple[int, int, dict]] = [
        (new_id[u], new_id[v], d) for u, v, k, d in old if k not in captured
    ]
    if plan.preserved:
        data = {k: d for _, _, k, d in old if k in captured}
        for r, j in plan.preserved:
            e = rule.rhs_edges[r]
            for k in match.edges[j]:
                edges.append((rhs_id[e.source], rhs_id[e.target], data[k]))
    for r in plan.created_edges:
        e = rule.rhs_edges[r]
        created = {"label": e.label, "rule": rule.name}
        if step is not None:
            created["step"] = step
        edges.append((rhs_id[e.source], rhs_id[e.target], created))
    return assemble(attrs, edges), new_id
