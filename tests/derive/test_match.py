"""Matching: lexicographic order, injectivity, symbol tests, parallel capture, dangling."""

from __future__ import annotations

from derive_fixtures import P, nt, nt_edge

from rgdsl.derive import (
    Match,
    applicable_matches,
    applicable_rules,
    iter_matches,
)
from rgdsl.derive.design import from_records
from rgdsl.derive.rule import PatternEdge, Rule


def chain(*symbols: str, edges=None):
    nodes = [(nt(s), s, {}) for s in symbols]
    if edges is None:
        edges = [(i, i + 1, nt_edge("e")) for i in range(len(symbols) - 1)]
    return from_records(nodes, edges)


def two_node_rule(symbol=None) -> Rule:
    return Rule("r", (P("a"), P("b")), (PatternEdge(0, 1, symbol),), (), ())


def test_matches_come_in_lexicographic_order_of_host_indices() -> None:
    G = chain(
        "x", "x", "x", edges=[(2, 0, nt_edge("e")), (0, 1, nt_edge("e")), (1, 2, nt_edge("e"))]
    )
    got = [m.nodes for m in iter_matches(two_node_rule(), G)]
    assert got == [(0, 1), (1, 2), (2, 0)]


def test_node_symbol_must_equal_the_pattern_symbol() -> None:
    G = chain("a", "b", "a", edges=[])
    rule = Rule("r", (P("n", "a"),), (), (), ())
    assert [m.nodes for m in iter_matches(rule, G)] == [(0,), (2,)]


def test_matching_is_injective() -> None:
    G = chain("x", edges=[(0, 0, nt_edge("e"))])
    rule = Rule("r", (P("a"), P("b")), (), (), ())
    assert list(iter_matches(rule, G)) == []


def test_edge_symbol_filters_and_none_matches_any_edge() -> None:
    G = chain("x", "x", edges=[(0, 1, nt_edge("e")), (0, 1, nt_edge("f"))])
    assert [m.edges for m in iter_matches(two_node_rule("f"), G)] == [((1,),)]
    assert [m.edges for m in iter_matches(two_node_rule(None), G)] == [((0, 1),)]


def test_pattern_edge_direction_matters() -> None:
    G = chain("x", "x", edges=[(1, 0, nt_edge("e"))])
    assert [m.nodes for m in iter_matches(two_node_rule(), G)] == [(1, 0)]


def test_pattern_edge_captures_all_parallel_matching_edges() -> None:
    G = chain("x", "x", edges=[(0, 1, nt_edge("e")), (1, 0, nt_edge("e")), (0, 1, nt_edge("e"))])
    (m, _) = iter_matches(two_node_rule("e"), G)
    assert m == Match((0, 1), ((0, 2),))


def test_dangling_match_is_not_applicable() -> None:
    # delete a node that has an edge the pattern does not capture
    G = chain("c", "x", edges=[(1, 0, nt_edge("e"))])
    rule = Rule("drop", (P("c", "c"),), (), (), ())
    assert len(list(iter_matches(rule, G))) == 1
    assert applicable_matches(rule, G) == []


def test_capturing_the_edge_makes_the_deletion_applicable() -> None:
    G = chain("c", "x", edges=[(1, 0, nt_edge("e"))])
    rule = Rule("drop", (P("c", "c"), P("p")), (PatternEdge(1, 0, None),), (), ())
    assert applicable_matches(rule, G) == [Match((0, 1), ((0,),))]


def test_applicable_rules_lists_rule_indices_in_order(standard) -> None:
    from rgdsl.derive import apply_rule, initial_graph

    G = initial_graph(standard)
    assert applicable_rules(standard, G) == [0]
    G = apply_rule(G, standard.rules[0], applicable_matches(standard.rules[0], G)[0])
    # append_body, make_body_with/without_legs, end_tail, end_head, 4 body joints
    assert applicable_rules(standard, G) == [1, 2, 3, 6, 7, 10, 11, 12, 13]
