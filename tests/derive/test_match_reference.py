"""The matcher against a brute-force reference on random small graphs and patterns."""

from __future__ import annotations

from itertools import permutations

from derive_fixtures import nt, nt_edge
from hypothesis import event, given, settings
from hypothesis import strategies as st

from rgdsl.derive import (
    Match,
    applicable_matches,
    first_applicable_match,
    is_applicable,
    iter_matches,
)
from rgdsl.derive.design import from_records, ordered_edges
from rgdsl.derive.rule import PatternEdge, PatternNode, RhsNode, Rule

NODE_SYMBOLS = st.sampled_from(["a", "b"])
EDGE_SYMBOLS = st.sampled_from(["e", "f", None])


@st.composite
def host(draw, min_edges: int = 0):
    n = draw(st.integers(1, 5))
    nodes = [(nt(draw(NODE_SYMBOLS)), "n", {}) for _ in range(n)]
    pair = st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), EDGE_SYMBOLS)
    edges = [(u, v, nt_edge(s)) for u, v, s in draw(st.lists(pair, min_size=min_edges, max_size=8))]
    return from_records(nodes, edges)


@st.composite
def pattern(draw, max_nodes: int = 3, max_edges: int = 3):
    """A rule's LHS; its RHS keeps a drawn subset of the LHS nodes (the rest are deleted)."""
    n = draw(st.integers(1, max_nodes))
    nodes = tuple(PatternNode(f"p{i}", draw(st.one_of(st.none(), NODE_SYMBOLS))) for i in range(n))
    pair = st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), EDGE_SYMBOLS)
    edges = tuple(PatternEdge(u, v, s) for u, v, s in draw(st.lists(pair, max_size=max_edges)))
    kept = sorted(draw(st.sets(st.integers(0, n - 1))))
    return Rule("r", nodes, edges, tuple(RhsNode(f"k{i}", i) for i in kept), ())


def brute_force(rule: Rule, G) -> list[Match]:
    """Every injective map, filtered by the definition, in lexicographic order."""
    edges = ordered_edges(G)
    out = []
    for image in permutations(range(len(G)), len(rule.lhs_nodes)):
        if any(
            p.symbol is not None and G.nodes[v]["label"].symbol != p.symbol
            for p, v in zip(rule.lhs_nodes, image, strict=True)
        ):
            continue
        captured = []
        for pe in rule.lhs_edges:
            keys = tuple(
                k
                for u, v, k, lab in edges
                if u == image[pe.source]
                and v == image[pe.target]
                and (pe.symbol is None or lab.symbol == pe.symbol)
            )
            captured.append(keys)
        if all(captured):
            out.append(Match(tuple(image), tuple(captured)))
    return sorted(out, key=lambda m: m.nodes)


def brute_force_applicable(rule: Rule, G, match: Match) -> bool:
    """The dangling condition from its definition: every host edge that touches a host node
    the rule deletes (an LHS node no RHS node keeps) is one the match captured."""
    kept = {r.lhs_index for r in rule.rhs_nodes}
    deleted = {match.nodes[i] for i in range(len(rule.lhs_nodes)) if i not in kept}
    captured = {k for keys in match.edges for k in keys}
    return all(k in captured for u, v, k, _ in ordered_edges(G) if u in deleted or v in deleted)


@settings(max_examples=300, deadline=None)
@given(pattern(), host())
def test_matcher_equals_brute_force(rule: Rule, G) -> None:
    assert list(iter_matches(rule, G)) == brute_force(rule, G)


@settings(max_examples=300, deadline=None)
@given(pattern(max_nodes=2, max_edges=1), host(min_edges=2))  # patterns that often match
def test_dangling_condition_equals_brute_force(rule: Rule, G) -> None:
    matches = brute_force(rule, G)
    applicable = [m for m in matches if brute_force_applicable(rule, G, m)]
    event(
        "no match"
        if not matches
        else "all applicable"
        if applicable == matches
        else "some refused by the dangling condition"
    )
    assert [is_applicable(rule, G, m) for m in matches] == [m in applicable for m in matches]
    assert applicable_matches(rule, G) == applicable
    assert first_applicable_match(rule, G) == (applicable[0] if applicable else None)
