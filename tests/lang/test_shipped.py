"""The shipped grammars: each compiles cleanly and matches its original DOT file rule for rule.

The DOT files are test data beside the checkout (``../shared``); those tests skip without it.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.rule import EdgeLabel, NodeLabel
from rgdsl.lang import check_file, load_grammar
from rgdsl.resources import list_shipped, resolve

#: shipped grammar -> (original DOT file, rules of the DOT to drop)
ORIGINS = {
    "standard": ("grammar_apr30.dot", ()),
    "simple": ("grammar_apr30.dot", ("make_long_limb_link", "make_acute_lift_limb_joint")),
    "asymmetric": ("grammar_apr30_asym.dot", ()),
    "wheel": ("grammar_apr30_wheel.dot", ()),
    "headtail": ("grammar_jan21.dot", ()),
}
RULE_COUNTS = {"standard": 20, "simple": 18, "asymmetric": 20, "wheel": 21, "headtail": 22}


def test_all_five_grammars_ship() -> None:
    assert set(ORIGINS) <= set(list_shipped("grammars"))


@pytest.mark.parametrize("name", sorted(ORIGINS))
def test_shipped_grammar_compiles_without_any_diagnostic(name: str) -> None:
    assert check_file(resolve("grammars", name)) == []
    grammar = load_grammar(name)
    assert grammar.name == name and len(grammar.rules) == RULE_COUNTS[name]


@pytest.mark.parametrize("name", sorted(ORIGINS))
def test_rule_names_and_order_match_the_original(name: str, original_grammars: Path) -> None:
    dot, dropped = ORIGINS[name]
    names = re.findall(r"^digraph\s+(\w+)", (original_grammars / dot).read_text(), re.M)
    expected = tuple(n for n in names if n not in dropped)
    assert load_grammar(name).rule_names == expected


@pytest.mark.parametrize("name", sorted(set(ORIGINS) - {"simple"}))
def test_equals_the_dot_import(name: str, original_grammars: Path) -> None:
    from rgdsl.lang.dot import import_dot

    dot, _ = ORIGINS[name]
    imported, _ = import_dot((original_grammars / dot).read_text(), name=name)
    grammar = load_grammar(name)
    assert imported is not None
    assert imported.rules == grammar.rules
    assert imported == grammar and imported.content_hash == grammar.content_hash


def test_simple_is_standard_minus_two_rules() -> None:
    standard, simple = load_grammar("standard"), load_grammar("simple")
    kept = [r for r in standard.rules if r.name not in ORIGINS["simple"][1]]
    assert simple.rules == tuple(kept)


def test_asymmetric_mirrors_only_the_right_mount() -> None:
    rule = load_grammar("asymmetric").rule("make_body_with_legs")
    names = [n.name for n in rule.rhs_nodes]
    assert names == [
        "body",
        "limb_mount_l",
        "limb_mount_r",
        "limb_link_l",
        "limb_link_r",
        "limb_l",
        "limb_r",
    ]
    mounts = [e for e in rule.rhs_edges if e.label and e.label.joint]
    assert [(names[e.target], e.label.mirror) for e in mounts] == [
        ("limb_mount_l", False),
        ("limb_mount_r", True),
    ]


def test_wheel_ends_a_limb_with_a_velocity_controlled_cylinder() -> None:
    rule = load_grammar("wheel").rules[20]
    assert rule.name == "end_limb_with_wheel"
    assert [n.name for n in rule.rhs_nodes] == ["parent", "wheel"]
    assert rule.rhs_nodes[1].label == NodeLabel(
        "link", LinkAttrs(shape="cylinder", length=0.05, radius=0.1)
    )
    assert rule.rhs_edges[0].label == EdgeLabel(
        "joint", JointAttrs(axis=(1.0, 0.0, 0.0), control="velocity")
    )


def test_headtail_head_limb_points_forward_from_the_front() -> None:
    g = load_grammar("headtail")
    head = g.rule("make_head_limb")
    assert [n.name for n in head.rhs_nodes] == ["child", "limb_link", "limb", "limb_mount"]
    assert head.rhs_edges[0].label.joint == JointAttrs(
        type="fixed", offset=0.0, rotation_axis=(0.0, 1.0, 0.0), rotation_angle=math.pi
    )
    tail = g.rule("make_tail_limb")
    assert tail.rhs_edges[0].label.joint == JointAttrs(type="fixed", offset=1.0)


def test_headtail_moves_both_edges_when_finishing_a_body() -> None:
    rule = load_grammar("headtail").rule("make_body_without_legs")
    assert [n.name for n in rule.lhs_nodes] == ["body", "parent", "child"]
    assert [n.name for n in rule.rhs_nodes] == ["parent", "child", "body_link"]
    assert [(e.source, e.target, e.name) for e in rule.rhs_edges] == [
        (0, 2, "parent_edges"),
        (2, 1, "child_edges"),
    ]
    assert rule.deleted == (0,)
