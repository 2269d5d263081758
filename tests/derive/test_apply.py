"""Rewriting: node and edge rules, preserved edges, mirrored pairs, and the exact ordering."""

from __future__ import annotations

import pytest
from derive_fixtures import MOUNT_JOINT, link, nt, nt_edge

from rgdsl.derive import (
    DeriveError,
    Match,
    applicable_matches,
    apply_rule,
    derive,
    initial_graph,
    ordered_edges,
)
from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.derivation import Step
from rgdsl.derive.design import from_records
from rgdsl.derive.rule import EdgeLabel


def first(rule, G):
    return applicable_matches(rule, G)[0]


def labels(G):
    return [G.nodes[v]["label"].symbol for v in range(len(G))]


def edges(G):
    return [(u, v, lab.symbol) for u, v, _, lab in ordered_edges(G)]


def test_node_rule_replaces_the_start_node_with_a_chain(standard) -> None:
    G = apply_rule(initial_graph(standard), standard.rules[0], Match((0,), ()))
    assert labels(G) == ["head", "body", "tail"]
    assert edges(G) == [(0, 1, "body_joint"), (1, 2, "body_joint")]


def test_result_is_a_new_graph(standard) -> None:
    G0 = initial_graph(standard)
    apply_rule(G0, standard.rules[0], Match((0,), ()))
    assert labels(G0) == ["robot"]


def test_untouched_nodes_come_first_then_kept_then_created(standard) -> None:
    G = derive(standard, [Step("make_robot")])
    G = apply_rule(G, standard.rule("append_body"), first(standard.rule("append_body"), G))
    # head (untouched), tail and body (kept, LHS order: tail then parent), new body
    assert labels(G) == ["head", "tail", "body", "body"]
    # untouched edges (none: head->body stays, it is not captured) ...
    assert edges(G) == [(0, 2, "body_joint"), (2, 3, "body_joint"), (3, 1, "body_joint")]


def test_preserved_edges_keep_their_attributes_and_move(toy) -> None:
    hinge = EdgeLabel("joint", JointAttrs(kp=0.7))
    G = from_records([(nt("a"), "a", {}), (nt("b"), "b", {})], [(0, 1, hinge), (0, 1, hinge)])
    G = apply_rule(G, toy.rule("grow"), first(toy.rule("grow"), G))
    assert labels(G) == ["b", "a", "c"]
    got = ordered_edges(G)
    assert [(u, v) for u, v, _, _ in got] == [(1, 2), (1, 2), (2, 0)]
    assert got[0][3] is hinge and got[1][3] is hinge
    assert got[2][3] == nt_edge("e")


def test_edge_rule_replaces_one_edge_and_moves_both_endpoints_last(standard) -> None:
    G = derive(standard, [Step("make_robot")])
    rule = standard.rule("make_roll_body_joint")
    G = apply_rule(G, rule, first(rule, G))
    assert labels(G) == ["tail", "head", "body"]
    assert edges(G) == [(2, 0, "body_joint"), (1, 2, "joint")]
    assert ordered_edges(G)[1][3].joint.axis == (1.0, 0.0, 0.0)


def test_kept_node_is_terminalised_in_place(standard) -> None:
    G = derive(standard, [Step("make_robot"), Step("make_body_without_legs")])
    body = G.nodes[2]["label"]
    assert body.is_terminal and body.link.length == 0.15 and body.link.density == 3.0


def test_mirrored_pair_is_two_parallel_edges_second_mirrored(standard) -> None:
    G = derive(standard, [Step("make_robot"), Step("make_body_with_legs")])
    mount = [(u, v, lab) for u, v, _, lab in ordered_edges(G) if lab.joint == MOUNT_JOINT]
    assert len(mount) == 2
    assert mount[0][:2] == mount[1][:2]
    assert [m[2].mirror for m in mount] == [False, True]


def test_override_applies_on_top_of_the_new_label(toy) -> None:
    G = from_records([(nt("b"), "b", {})], [])
    G = apply_rule(G, toy.rule("finish_b"), Match((0,), ()))
    assert G.nodes[0]["label"].link == LinkAttrs(radius=0.03)


def test_override_only_keeps_the_other_attributes(toy) -> None:
    G = from_records([(link(LinkAttrs(radius=0.07)), "x", {})], [])
    G = apply_rule(G, toy.rule("stretch"), Match((0,), ()))
    assert G.nodes[0]["label"].link == LinkAttrs(radius=0.07, length=0.5)


def test_override_on_a_nonterminal_is_an_error(toy) -> None:
    from dataclasses import replace

    from rgdsl.derive.rule import PatternNode

    rule = toy.rule("stretch")
    rule = replace(rule, lhs_nodes=(PatternNode("x", "b"),))
    G = from_records([(nt("b"), "b", {})], [])
    with pytest.raises(DeriveError, match="nonterminal"):
        apply_rule(G, rule, Match((0,), ()))


def test_dangling_match_is_refused(toy) -> None:
    G = from_records([(nt("a"), "a", {}), (nt("c"), "c", {})], [(0, 1, nt_edge("e"))])
    with pytest.raises(DeriveError, match="dangling"):
        apply_rule(G, toy.rule("drop_c"), Match((1,), ()))


def test_deleting_rule_removes_node_and_its_captured_edge(standard) -> None:
    G = derive(standard, [Step("make_robot"), Step("end_head")])
    assert labels(G) == ["tail", "body"]
    assert edges(G) == [(1, 0, "body_joint")]


def test_created_nodes_record_rule_and_step(standard) -> None:
    G = apply_rule(initial_graph(standard), standard.rules[0], Match((0,), ()), step=1)
    assert G.nodes[1]["rule"] == "make_robot" and G.nodes[1]["step"] == 1
    assert G.nodes[1]["name"] == "body"


def test_created_edges_record_provenance_and_preserved_edges_keep_theirs(standard) -> None:
    G = derive(standard, [Step("make_robot"), Step("append_body")])
    data = {k: G.edges[u, v, k] for u, v, k, _ in ordered_edges(G)}
    # head->body is untouched and body->new body is make_robot's body->tail edge, preserved
    # and re-attached by append_body: both keep step 1. new body->tail is created at step 2.
    assert [(d["rule"], d["step"]) for d in data.values()] == [
        ("make_robot", 1),
        ("make_robot", 1),
        ("append_body", 2),
    ]
