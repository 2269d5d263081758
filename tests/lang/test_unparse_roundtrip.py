"""Property: any compiled grammar the printer accepts compiles back from its text unchanged."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.grammar import Grammar, Symbol
from rgdsl.derive.rule import (
    EdgeLabel,
    NodeLabel,
    PatternEdge,
    PatternNode,
    RhsEdge,
    RhsNode,
    Rule,
)
from rgdsl.lang.unparse import grammar_to_rg

lang = pytest.importorskip("rgdsl.lang")
if not hasattr(lang, "compile_source"):
    pytest.skip("the .rg compiler is not available yet", allow_module_level=True)

SYMBOLS = (
    Symbol("a", "node", False),
    Symbol("b", "node", False),
    Symbol("e", "edge", False),
    Symbol("link", "node", True),
    Symbol("joint", "edge", True),
)

non_negative = st.floats(min_value=0.0, max_value=1e3, allow_nan=False)
positive = st.floats(min_value=1e-6, max_value=1e3)
anywhere = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
unit = st.floats(min_value=0.0, max_value=1.0)
vec = st.tuples(anywhere, anywhere, anywhere).filter(any)
color = st.tuples(unit, unit, unit)
angle = st.one_of(
    st.integers(-360, 360).map(lambda d: math.radians(d)),
    st.floats(min_value=-10.0, max_value=10.0, allow_nan=False),
)


@st.composite
def link_attrs(draw: st.DrawFn) -> LinkAttrs:
    return LinkAttrs(
        shape=draw(st.sampled_from(["capsule", "cylinder"])),
        length=draw(non_negative),
        radius=draw(positive),
        density=draw(non_negative),
        friction=draw(non_negative),
        color=draw(color),
        base=draw(st.booleans()),
    )


@st.composite
def joint_attrs(draw: st.DrawFn) -> JointAttrs:
    rotation = draw(angle) or 0.0  # a rotation by (-)0 is canonically +0 about z
    limits = draw(st.none() | st.tuples(angle, angle).map(lambda p: (min(p), max(p))))
    return JointAttrs(
        type=draw(st.sampled_from(["hinge", "fixed", "free"])),
        offset=draw(anywhere),
        rotation_axis=draw(vec) if rotation != 0.0 else (0.0, 0.0, 1.0),
        rotation_angle=rotation,
        axis=draw(vec),
        kp=draw(non_negative),
        kd=draw(non_negative),
        torque=draw(non_negative),
        control=draw(st.sampled_from(["position", "velocity"])),
        limits=limits,
        color=draw(color),
    )


node_label = st.one_of(
    st.sampled_from([NodeLabel("a"), NodeLabel("b")]),
    link_attrs().map(lambda attrs: NodeLabel("link", attrs)),
)
edge_label = st.builds(
    EdgeLabel,
    st.sampled_from([None, "e"]),
    st.none(),
    st.booleans(),
) | st.builds(lambda j, m: EdgeLabel("joint", j, m), joint_attrs(), st.booleans())


@st.composite
def node_rule(draw: st.DrawFn, name: str) -> Rule:
    kept_label = draw(st.none() | node_label)
    created = draw(st.lists(node_label, min_size=0 if kept_label else 1, max_size=3))
    rhs = [RhsNode("n0", 0, kept_label)] + [
        RhsNode(f"n{i + 1}", None, label) for i, label in enumerate(created)
    ]
    n = len(rhs)
    edges = []
    if n > 1:  # a tree-ish right-hand side: edges point from an earlier node to a later one
        pairs = st.integers(1, n - 1).flatmap(
            lambda t: st.tuples(st.integers(0, t - 1), st.just(t))
        )
        edges = draw(st.lists(st.tuples(pairs, edge_label), max_size=4))
        edges = [(s, t, label) for (s, t), label in edges]
    return Rule(
        name,
        (PatternNode("n0", draw(st.sampled_from(["a", "b"]))),),
        (),
        tuple(rhs),
        tuple(RhsEdge(s, t, label) for s, t, label in edges),
    )


@st.composite
def edge_rule(draw: st.DrawFn, name: str) -> Rule:
    return Rule(
        name,
        (PatternNode("p", None), PatternNode("c", None)),
        (PatternEdge(0, 1, "e"),),
        (RhsNode("p", 0), RhsNode("c", 1)),
        (RhsEdge(0, 1, draw(edge_label.filter(lambda lab: lab.symbol is not None))),),
    )


@st.composite
def grammars(draw: st.DrawFn) -> Grammar:
    kinds = draw(st.lists(st.booleans(), min_size=1, max_size=5))
    rules = [
        draw(node_rule(f"r{i}") if is_node else edge_rule(f"r{i}"))
        for i, is_node in enumerate(kinds)
    ]
    return Grammar("prop", "a", 40, SYMBOLS, tuple(rules))


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grammars())
def test_printed_grammar_compiles_back_equal(grammar):
    text = grammar_to_rg(grammar)
    again, diagnostics = lang.compile_source(text, path="prop.rg")
    errors = [str(d) for d in diagnostics if d.is_error]
    assert again is not None, "\n".join(errors) + "\n\n" + text
    assert again.rules == grammar.rules, text
    assert again.content_hash == grammar.content_hash
