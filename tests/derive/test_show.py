"""DOT views: GROOVE colours for rules, order labels for designs, one picture per step."""

from __future__ import annotations

from derive_fixtures import FROZEN_LAKE

from rgdsl.derive import replay_indices
from rgdsl.derive.show import CREATED, DELETED, KEPT, derivation_to_dots, design_to_dot, rule_to_dot


def line(dot: str, start: str) -> str:
    return next(x for x in dot.splitlines() if x.strip().startswith(start))


def test_rule_sides_are_side_by_side_clusters(standard) -> None:
    dot = rule_to_dot(standard.rule("append_body"))
    assert "subgraph cluster_L" in dot and "subgraph cluster_R" in dot and "rankdir=LR" in dot


def test_deleted_nodes_and_edges_are_blue_dashed(standard) -> None:
    dot = rule_to_dot(standard.rule("end_limb"))
    assert DELETED in line(dot, "L0 [")  # the limb
    assert DELETED in line(dot, "L1 -> L0")  # its edge
    assert KEPT in line(dot, "L1 [")  # the parent stays


def test_created_items_are_green_and_preserved_edges_black(standard) -> None:
    dot = rule_to_dot(standard.rule("append_body"))
    assert CREATED in line(dot, "R2 [")  # the new body
    assert KEPT in line(dot, "R1 -> R2")  # the preserved parent_edges
    assert CREATED in line(dot, "R2 -> R0")


def test_design_labels_show_node_order_and_edge_keys(standard) -> None:
    from rgdsl.derive import derive

    G = derive(standard, replay_indices(standard, [0]).steps)
    dot = design_to_dot(G)
    assert '"0: head"' in dot and "n1 -> n2" in dot and '"1: body_joint"' in dot


def test_one_picture_per_state_with_created_nodes_highlighted(standard) -> None:
    steps = list(replay_indices(standard, FROZEN_LAKE).steps)
    dots = list(derivation_to_dots(standard, steps))
    assert len(dots) == len(steps) + 1
    assert "step 10: make_body_with_legs at nodes [0]" in dots[10]
    assert CREATED in dots[10]


def test_labels_are_quoted_safely() -> None:
    from rgdsl.derive.design import from_records
    from rgdsl.derive.rule import NodeLabel

    G = from_records([(NodeLabel('we"ird\\'), "x", {})], [])
    assert r'"0: we\"ird\\"' in design_to_dot(G)
