"""The compiled ``standard.rg`` against original-semantics §1.9, and its content hash."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.grammar import Grammar
from rgdsl.derive.rule import EdgeLabel, NodeLabel, PatternEdge, PatternNode, RhsEdge, RhsNode
from rgdsl.lang import compile_source, load_grammar

STANDARD_TEXT = (Path(__file__).resolve().parents[2] / "grammars" / "standard.rg").read_text()

RULES = [
    "make_robot",
    "append_body",
    "make_body_with_legs",
    "make_body_without_legs",
    "append_limb_link",
    "end_limb",
    "end_tail",
    "end_head",
    "make_normal_limb_link",
    "make_long_limb_link",
    "make_fixed_body_joint",
    "make_roll_body_joint",
    "make_swing_body_joint",
    "make_lift_body_joint",
    "make_left_roll_limb_joint",
    "make_right_roll_limb_joint",
    "make_swing_limb_joint",
    "make_acute_lift_limb_joint",
    "make_obtuse_lift_limb_joint",
    "make_backwards_lift_limb_joint",
]
BODY = LinkAttrs(length=0.15, radius=0.045, density=3.0)
MOUNT = JointAttrs(
    type="fixed", offset=0.5, rotation_axis=(0.0, 1.0, 0.0), rotation_angle=math.radians(90)
)
GREEN = (0.0, 0.5, 0.0)


@pytest.fixture(scope="module")
def standard() -> Grammar:
    return load_grammar("standard")


def test_standard_has_the_20_rules_in_code_order(standard: Grammar) -> None:
    assert standard.rule_names == tuple(RULES)
    assert (standard.name, standard.start, standard.max_steps) == ("standard", "robot", 40)


def test_symbols_are_in_canonical_order(standard: Grammar) -> None:
    assert [(s.name, s.kind, s.terminal) for s in standard.symbols] == [
        ("body", "node", False),
        ("head", "node", False),
        ("limb", "node", False),
        ("limb_link", "node", False),
        ("robot", "node", False),
        ("tail", "node", False),
        ("body_joint", "edge", False),
        ("limb_joint", "edge", False),
        ("link", "node", True),
        ("joint", "edge", True),
    ]


def test_make_robot_creates_the_head_body_tail_chain(standard: Grammar) -> None:
    r = standard.rule("make_robot")
    assert r.lhs_nodes == (PatternNode("robot", "robot"),)
    assert [n.label for n in r.rhs_nodes] == [
        NodeLabel("head"),
        NodeLabel("body"),
        NodeLabel("tail"),
    ]
    assert all(n.lhs_index is None for n in r.rhs_nodes)
    assert r.rhs_edges == (
        RhsEdge(0, 1, EdgeLabel("body_joint")),
        RhsEdge(1, 2, EdgeLabel("body_joint")),
    )


def test_append_body_preserves_the_parent_edges(standard: Grammar) -> None:
    r = standard.rule("append_body")
    assert r.lhs_nodes == (PatternNode("tail", "tail"), PatternNode("parent", None))
    assert r.lhs_edges == (PatternEdge(1, 0, None, "parent_edges"),)
    # kept (LHS order) first, then created
    assert r.rhs_nodes == (
        RhsNode("tail", 0, NodeLabel("tail")),
        RhsNode("parent", 1, None),
        RhsNode("body", None, NodeLabel("body")),
    )
    assert r.rhs_edges == (
        RhsEdge(1, 2, None, "parent_edges"),
        RhsEdge(2, 0, EdgeLabel("body_joint")),
    )


def test_make_body_with_legs_terminalises_in_place_with_a_mirrored_pair(standard: Grammar) -> None:
    r = standard.rule("make_body_with_legs")
    assert r.rhs_nodes == (
        RhsNode("body", 0, NodeLabel("link", BODY)),
        RhsNode("limb_mount", None, NodeLabel("link", LinkAttrs(length=0.1, radius=0.025))),
        RhsNode("limb_link", None, NodeLabel("limb_link")),
        RhsNode("limb", None, NodeLabel("limb")),
    )
    assert r.rhs_edges == (
        RhsEdge(0, 1, EdgeLabel("joint", MOUNT)),
        RhsEdge(0, 1, EdgeLabel("joint", MOUNT, mirror=True)),
        RhsEdge(1, 2, EdgeLabel("limb_joint")),
        RhsEdge(2, 3, EdgeLabel(None)),
    )


def test_node_refinement_compiles_to_a_one_node_rule(standard: Grammar) -> None:
    r = standard.rule("make_body_without_legs")
    assert r.lhs_nodes == (PatternNode("body", "body"),)
    assert r.rhs_nodes == (RhsNode("body", 0, NodeLabel("link", BODY, type_name="body_segment")),)
    assert r.rhs_nodes[0].label.type_name == "body_segment"
    assert (r.lhs_edges, r.rhs_edges) == ((), ())


def test_edge_refinement_compiles_to_a_parent_child_rule(standard: Grammar) -> None:
    r = standard.rule("make_roll_body_joint")
    assert r.lhs_nodes == (PatternNode("parent", None), PatternNode("child", None))
    assert r.lhs_edges == (PatternEdge(0, 1, "body_joint"),)
    assert r.rhs_nodes == (RhsNode("parent", 0, None), RhsNode("child", 1, None))
    assert r.rhs_edges == (RhsEdge(0, 1, EdgeLabel("joint", JointAttrs(axis=(1.0, 0.0, 0.0)))),)
    assert r.kind == "edge"


@pytest.mark.parametrize(
    ("rule", "joint"),
    [
        ("make_fixed_body_joint", JointAttrs(type="fixed")),
        ("make_swing_body_joint", JointAttrs(axis=(0.0, 1.0, 0.0), color=GREEN)),
        ("make_lift_body_joint", JointAttrs(axis=(0.0, 0.0, 1.0))),
        (
            "make_left_roll_limb_joint",
            JointAttrs(
                rotation_axis=(0.0, 1.0, 0.0),
                rotation_angle=math.radians(-90),
                axis=(1.0, 0.0, 0.0),
            ),
        ),
        (
            "make_right_roll_limb_joint",
            JointAttrs(
                rotation_axis=(0.0, 1.0, 0.0), rotation_angle=math.radians(90), axis=(1.0, 0.0, 0.0)
            ),
        ),
        ("make_swing_limb_joint", JointAttrs(axis=(0.0, 1.0, 0.0), color=GREEN)),
        (
            "make_acute_lift_limb_joint",
            JointAttrs(rotation_axis=(0.0, 0.0, 1.0), rotation_angle=math.radians(120)),
        ),
        (
            "make_obtuse_lift_limb_joint",
            JointAttrs(rotation_axis=(0.0, 0.0, 1.0), rotation_angle=math.radians(60)),
        ),
        (
            "make_backwards_lift_limb_joint",
            JointAttrs(rotation_axis=(0.0, 0.0, 1.0), rotation_angle=math.radians(-60)),
        ),
    ],
)
def test_joint_rule_constants(standard: Grammar, rule: str, joint: JointAttrs) -> None:
    assert standard.rule(rule).rhs_edges[0].label == EdgeLabel("joint", joint)


@pytest.mark.parametrize(
    ("rule", "link"),
    [
        ("make_normal_limb_link", LinkAttrs(length=0.1, radius=0.025)),
        ("make_long_limb_link", LinkAttrs(length=0.15, radius=0.025)),
    ],
)
def test_limb_link_rule_constants(standard: Grammar, rule: str, link: LinkAttrs) -> None:
    assert standard.rule(rule).rhs_nodes[0].label == NodeLabel("link", link)


@pytest.mark.parametrize(
    ("rule", "lhs", "kept"),
    [
        ("end_limb", ("limb", None), ("parent",)),
        ("end_tail", ("tail", None), ("parent",)),
        ("end_head", ("head", None), ("child",)),
    ],
)
def test_end_rules_delete_the_nonterminal(
    standard: Grammar, rule: str, lhs: tuple, kept: tuple
) -> None:
    r = standard.rule(rule)
    assert tuple(n.symbol for n in r.lhs_nodes) == lhs
    assert tuple(n.name for n in r.rhs_nodes) == kept
    assert r.deleted == (0,) and r.rhs_edges == ()


def test_every_number_is_a_float(standard: Grammar) -> None:
    for rule in standard.rules:
        for n in rule.rhs_nodes:
            if n.label is not None and n.label.link is not None:
                assert all(
                    isinstance(getattr(n.label.link, f), float)
                    for f in ("length", "radius", "density")
                )
        for e in rule.rhs_edges:
            if e.label is not None and e.label.joint is not None:
                j = e.label.joint
                assert all(
                    isinstance(v, float)
                    for v in (*j.axis, *j.rotation_axis, j.offset, j.rotation_angle)
                )


# ---- content hash ---------------------------------------------------------------------------


def _hash(text: str) -> str:
    grammar, diags = compile_source(text, path="s.rg")
    assert grammar is not None, diags
    return grammar.content_hash


def test_hash_ignores_comments_and_layout() -> None:
    lines = [line for line in STANDARD_TEXT.splitlines() if not line.lstrip().startswith("#")]
    relaid = "\n\n".join("   " + line + "   # note" for line in lines if line.strip())
    assert _hash(relaid) == _hash(STANDARD_TEXT)


def test_hash_ignores_type_and_local_names() -> None:
    end_head = "    head -> child\n  }\n  rhs { child }"
    assert end_head in STANDARD_TEXT
    text = STANDARD_TEXT.replace("body_segment", "segment_of_body")
    text = text.replace(end_head, end_head.replace("child", "kid"))
    assert _hash(text) == _hash(STANDARD_TEXT)


def test_hash_ignores_unit_spelling() -> None:
    assert _hash(STANDARD_TEXT.replace("0.15 m,", "15 cm,", 1)) == _hash(STANDARD_TEXT)


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("length: 0.15 m, radius: 0.045 m", "length: 0.16 m, radius: 0.045 m"),
        ("density: 3 kg/m", "density: 3.5 kg/m"),
        ("offset: 0.5", "offset: 0.6"),
        ("rotation: 90 deg about [0, 1, 0] }", "rotation: 91 deg about [0, 1, 0] }"),
        ("color: [0, 0.5, 0] }\njoint lift", "color: [0, 0.6, 0] }\njoint lift"),
        ("axis: [1, 0, 0] }", "axis: [1, 1, 0] }"),
        ("max_steps 40", "max_steps 41"),
        ("start robot", "start robot\n# same"),
        ("mount_joint mirrored", "mount_joint"),
    ],
)
def test_hash_changes_with_any_constant(old: str, new: str) -> None:
    assert old in STANDARD_TEXT
    changed = STANDARD_TEXT.replace(old, new, 1)
    if new.endswith("# same"):
        assert _hash(changed) == _hash(STANDARD_TEXT)
    else:
        assert _hash(changed) != _hash(STANDARD_TEXT)
