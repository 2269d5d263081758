"""Grammars built directly from the compiled dataclasses, independent of the ``.rg`` compiler.

``standard_grammar()`` is ``grammars/standard.rg`` (= the original's grammar_apr30) written out
by hand: 20 rules in code-index order with the same constants. ``toy_grammar()`` is a small
grammar exercising the corners the standard one does not (preserved edges with attributes,
overrides, a rule whose match can dangle).
"""

from __future__ import annotations

import math

from rgdsl.derive.apply import apply_rule
from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.design import initial_graph
from rgdsl.derive.grammar import Grammar, Symbol
from rgdsl.derive.match import first_applicable_match
from rgdsl.derive.rule import (
    EdgeLabel,
    NodeLabel,
    PatternEdge,
    PatternNode,
    RhsEdge,
    RhsNode,
    Rule,
)

DEG = math.pi / 180.0

BODY = LinkAttrs(length=0.15, radius=0.045, density=3.0)
MOUNT = LinkAttrs(length=0.1, radius=0.025)
NORMAL_LINK = LinkAttrs(length=0.1, radius=0.025)
LONG_LINK = LinkAttrs(length=0.15, radius=0.025)
MOUNT_JOINT = JointAttrs(
    type="fixed", offset=0.5, rotation_axis=(0.0, 1.0, 0.0), rotation_angle=90 * DEG
)

BODY_JOINTS = {
    "make_fixed_body_joint": JointAttrs(type="fixed"),
    "make_roll_body_joint": JointAttrs(axis=(1.0, 0.0, 0.0)),
    "make_swing_body_joint": JointAttrs(axis=(0.0, 1.0, 0.0), color=(0.0, 0.5, 0.0)),
    "make_lift_body_joint": JointAttrs(axis=(0.0, 0.0, 1.0)),
}
LIMB_JOINTS = {
    "make_left_roll_limb_joint": JointAttrs(
        rotation_axis=(0.0, 1.0, 0.0), rotation_angle=-90 * DEG, axis=(1.0, 0.0, 0.0)
    ),
    "make_right_roll_limb_joint": JointAttrs(
        rotation_axis=(0.0, 1.0, 0.0), rotation_angle=90 * DEG, axis=(1.0, 0.0, 0.0)
    ),
    "make_swing_limb_joint": JointAttrs(axis=(0.0, 1.0, 0.0), color=(0.0, 0.5, 0.0)),
    "make_acute_lift_limb_joint": JointAttrs(
        rotation_axis=(0.0, 0.0, 1.0), rotation_angle=120 * DEG, axis=(0.0, 0.0, 1.0)
    ),
    "make_obtuse_lift_limb_joint": JointAttrs(
        rotation_axis=(0.0, 0.0, 1.0), rotation_angle=60 * DEG, axis=(0.0, 0.0, 1.0)
    ),
    "make_backwards_lift_limb_joint": JointAttrs(
        rotation_axis=(0.0, 0.0, 1.0), rotation_angle=-60 * DEG, axis=(0.0, 0.0, 1.0)
    ),
}


def link(attrs: LinkAttrs, type_name: str | None = None) -> NodeLabel:
    return NodeLabel("link", attrs, type_name=type_name)


def joint(attrs: JointAttrs, *, mirror: bool = False, type_name: str | None = None) -> EdgeLabel:
    return EdgeLabel("joint", attrs, mirror=mirror, type_name=type_name)


def nt(symbol: str) -> NodeLabel:
    return NodeLabel(symbol)


def nt_edge(symbol: str | None) -> EdgeLabel:
    return EdgeLabel(symbol)


def P(name: str, symbol: str | None = None) -> PatternNode:
    return PatternNode(name=name, symbol=symbol)


def refine_node(name: str, symbol: str, label: NodeLabel) -> Rule:
    """``rule name: symbol => label`` (terminalise a node in place)."""
    return Rule(name, (P(symbol, symbol),), (), (RhsNode(symbol, 0, label),), ())


def refine_edge(name: str, symbol: str, label: EdgeLabel) -> Rule:
    """``rule name: symbol => label`` for an edge: replace the edge by a new one."""
    return Rule(
        name,
        (P("parent"), P("child")),
        (PatternEdge(0, 1, symbol),),
        (RhsNode("parent", 0), RhsNode("child", 1)),
        (RhsEdge(0, 1, label),),
    )


def standard_rules() -> tuple[Rule, ...]:
    make_robot = Rule(
        "make_robot",
        (P("robot", "robot"),),
        (),
        (
            RhsNode("head", None, nt("head")),
            RhsNode("body", None, nt("body")),
            RhsNode("tail", None, nt("tail")),
        ),
        (RhsEdge(0, 1, nt_edge("body_joint")), RhsEdge(1, 2, nt_edge("body_joint"))),
    )
    append_body = Rule(
        "append_body",
        (P("tail", "tail"), P("parent")),
        (PatternEdge(1, 0, None, name="parent_edges"),),
        (RhsNode("tail", 0, nt("tail")), RhsNode("parent", 1), RhsNode("body", None, nt("body"))),
        (RhsEdge(1, 2, None, name="parent_edges"), RhsEdge(2, 0, nt_edge("body_joint"))),
    )
    make_body_with_legs = Rule(
        "make_body_with_legs",
        (P("body", "body"),),
        (),
        (
            RhsNode("body", 0, link(BODY, "body_segment")),
            RhsNode("limb_mount", None, link(MOUNT, "limb_mount")),
            RhsNode("limb_link", None, nt("limb_link")),
            RhsNode("limb", None, nt("limb")),
        ),
        (
            RhsEdge(0, 1, joint(MOUNT_JOINT, type_name="mount_joint")),
            RhsEdge(0, 1, joint(MOUNT_JOINT, mirror=True, type_name="mount_joint")),
            RhsEdge(1, 2, nt_edge("limb_joint")),
            RhsEdge(2, 3, nt_edge(None)),
        ),
    )
    make_body_without_legs = refine_node(
        "make_body_without_legs", "body", link(BODY, "body_segment")
    )
    append_limb_link = Rule(
        "append_limb_link",
        (P("limb", "limb"), P("parent")),
        (PatternEdge(1, 0, None),),
        (
            RhsNode("limb", 0, nt("limb")),
            RhsNode("parent", 1),
            RhsNode("limb_link", None, nt("limb_link")),
        ),
        (RhsEdge(1, 2, nt_edge("limb_joint")), RhsEdge(2, 0, nt_edge(None))),
    )

    def end(name: str, symbol: str, outgoing: bool) -> Rule:
        other = "child" if outgoing else "parent"
        edge = PatternEdge(0, 1, None) if outgoing else PatternEdge(1, 0, None)
        return Rule(name, (P(symbol, symbol), P(other)), (edge,), (RhsNode(other, 1),), ())

    rules = [
        make_robot,
        append_body,
        make_body_with_legs,
        make_body_without_legs,
        append_limb_link,
        end("end_limb", "limb", False),
        end("end_tail", "tail", False),
        end("end_head", "head", True),
        refine_node("make_normal_limb_link", "limb_link", link(NORMAL_LINK, "normal_limb_link")),
        refine_node("make_long_limb_link", "limb_link", link(LONG_LINK, "long_limb_link")),
    ]
    for name, attrs in BODY_JOINTS.items():
        rules.append(refine_edge(name, "body_joint", joint(attrs, type_name=name[5:])))
    for name, attrs in LIMB_JOINTS.items():
        rules.append(refine_edge(name, "limb_joint", joint(attrs, type_name=name[5:])))
    return tuple(rules)


def standard_symbols() -> tuple[Symbol, ...]:
    nodes = ("robot", "head", "body", "tail", "limb", "limb_link")
    return (
        *(Symbol(n, "node", False) for n in nodes),
        Symbol("body_joint", "edge", False),
        Symbol("limb_joint", "edge", False),
        Symbol("link", "node", True),
        Symbol("joint", "edge", True),
    )


def standard_grammar() -> Grammar:
    return Grammar("standard", "robot", 40, standard_symbols(), standard_rules())


def toy_grammar() -> Grammar:
    """``s`` → chain ``a -(e)-> b``; exercises preserved attributes, overrides and dangling.

    Rules, by index:
    0 start: s => a -(e)-> b
    1 grow: b with its incoming edges (preserved, named "in") => the edges go to a new c, c -(e)-> b
    2 finish_a: a => link (length 0.2)
    3 finish_b: b => link, then override radius 0.03
    4 finish_c: c => link
    5 join: e => hinge joint
    6 drop_c: delete a c node, with no edges in the pattern (refused while c has edges)
    7 stretch: any link => length 0.5 (override only)
    """
    A = LinkAttrs(length=0.2)
    rules = (
        Rule(
            "start",
            (P("s", "s"),),
            (),
            (RhsNode("a", None, nt("a")), RhsNode("b", None, nt("b"))),
            (RhsEdge(0, 1, nt_edge("e")),),
        ),
        Rule(
            "grow",
            (P("b", "b"), P("p")),
            (PatternEdge(1, 0, None, name="in"),),
            (RhsNode("b", 0), RhsNode("p", 1), RhsNode("c", None, nt("c"))),
            (RhsEdge(1, 2, None, name="in"), RhsEdge(2, 0, nt_edge("e"))),
        ),
        refine_node("finish_a", "a", link(A)),
        Rule(
            "finish_b",
            (P("b", "b"),),
            (),
            (RhsNode("b", 0, link(LinkAttrs()), overrides=(("radius", 0.03),)),),
            (),
        ),
        refine_node("finish_c", "c", link(LinkAttrs())),
        refine_edge("join", "e", joint(JointAttrs())),
        Rule("drop_c", (P("c", "c"),), (), (), ()),
        Rule(
            "stretch",
            (P("x", "link"),),
            (),
            (RhsNode("x", 0, overrides=(("length", 0.5),)),),
            (),
        ),
    )
    symbols = (
        *(Symbol(n, "node", False) for n in ("s", "a", "b", "c")),
        Symbol("e", "edge", False),
        Symbol("link", "node", True),
        Symbol("joint", "edge", True),
    )
    return Grammar("toy", "s", 10, symbols, rules)


#: The FrozenLake README sequence of original-semantics §1.11.
FROZEN_LAKE = [0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]

#: Its first-match node indices at every step (original-semantics §1.11).
FROZEN_LAKE_MATCHES = [
    [0], [2, 1], [1, 3], [2, 4], [3, 5], [0, 1],
    [0, 1], [1, 2], [1, 0], [0], [6, 5], [0],
    [4, 6], [3, 4], [5], [7, 8], [4, 5], [5],
    [0], [4, 6], [9, 5], [4, 9], [0], [6], [6],
]  # fmt: skip


def trace(grammar: Grammar, indices: list[int]):
    """Apply each rule index at its first applicable match; the matches and the final graph."""
    G = initial_graph(grammar)
    out = []
    for step, index in enumerate(indices, start=1):
        rule = grammar.rules[index]
        match = first_applicable_match(rule, G)
        out.append(list(match.nodes))
        G = apply_rule(G, rule, match, step=step)
    return out, G


def compiled_standard() -> Grammar:
    """``load_grammar("standard")``: a grammar that does not load fails the tests using it."""
    from rgdsl.lang import load_grammar

    return load_grammar("standard")


def large_design(segments: int, *, leg_links: int = 2, fanout: int = 1):
    """A walker-shaped design of ``segments`` body segments, each with a mirrored pair of
    ``leg_links``-link legs: ``segments * (1 + 2 * leg_links)`` links, the shape the standard
    grammar's designs have, for timing and bounding work on large designs. Segment i hangs
    off segment ``(i - 1) // fanout``: a chain for ``fanout=1``, a tree as shallow as a
    supercritical grammar's (and as MuJoCo's body-depth limit needs) for ``fanout=3``."""
    from rgdsl.derive.design import from_records

    body = link(LinkAttrs(length=0.15, radius=0.045, density=3.0))
    leg = link(LinkAttrs(length=0.1, radius=0.025))
    mount = JointAttrs(type="fixed", offset=0.5, rotation_axis=(0.0, 1.0, 0.0), rotation_angle=1.5)
    hinge = JointAttrs(type="hinge", axis=(0.0, 1.0, 0.0))
    nodes: list = []
    edges: list = []
    segment_node: list[int] = []
    for i in range(segments):
        seg = len(nodes)
        nodes.append((body, "body", {}))
        if i:
            edges.append((segment_node[(i - 1) // fanout], seg, joint(hinge)))
        segment_node.append(seg)
        parent = seg
        for i in range(leg_links):
            v = len(nodes)
            nodes.append((leg, "leg", {}))
            if i == 0:
                edges.append((parent, v, joint(mount)))
                edges.append((parent, v, joint(mount, mirror=True)))
            else:
                edges.append((parent, v, joint(hinge)))
            parent = v
    return from_records(nodes, edges)
