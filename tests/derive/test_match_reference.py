"""The matcher against a brute-force reference on random small graphs and patterns."""

from __future__ import annotations

from itertools import permutations

from derive_fixtures import nt, nt_edge
from hypothesis import given, settings
from hypothesis import strategies as st

from rgdsl.derive import Match, iter_matches
from rgdsl.derive.design import from_records, ordered_edges
from rgdsl.derive.rule import PatternEdge, PatternNode, Rule

NODE_SYMBOLS = st.sampled_from(["a", "b"])
EDGE_SYMBOLS = st.sampled_from(["e", "f", None])


@st.composite
def host(draw):
    n = draw(st.integers(1, 5))
    nodes = [(nt(draw(NODE_SYMBOLS)), "n", {}) for _ in range(n)]
    pair = st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), EDGE_SYMBOLS)
    edges = [(u, v, nt_edge(s)) for u, v, s in draw(st.lists(pair, max_size=8))]
    return from_records(nodes, edges)


@st.composite
def pattern(draw):
    n = draw(st.integers(1, 3))
    nodes = tuple(PatternNode(f"p{i}", draw(st.one_of(st.none(), NODE_SYMBOLS))) for i in range(n))
    pair = st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), EDGE_SYMBOLS)
    edges = tuple(PatternEdge(u, v, s) for u, v, s in draw(st.lists(pair, max_size=3)))
    return Rule("r", nodes, edges, (), ())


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


@settings(max_examples=300, deadline=None)
@given(pattern(), host())
def test_matcher_equals_brute_force(rule: Rule, G) -> None:
    assert list(iter_matches(rule, G)) == brute_force(rule, G)
