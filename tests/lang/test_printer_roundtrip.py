"""Properties: printed grammars (random compiled ones, random DOT imports) compile back equal."""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rgdsl import lang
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
from rgdsl.lang.printer import grammar_to_rg

SYMBOLS = (
    Symbol("a", "node", False),
    Symbol("b", "node", False),
    Symbol("e", "edge", False),
    Symbol("link", "node", True),
    Symbol("joint", "edge", True),
)

non_negative = st.floats(min_value=0.0, max_value=1e3, allow_nan=False)
positive = st.floats(min_value=1e-6, max_value=1e3)
size = st.floats(min_value=1e-3, max_value=1e3)  # lengths, radii, densities: MIN_SIZE up
anywhere = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
unit = st.floats(min_value=0.0, max_value=1.0)
vec = st.tuples(anywhere, anywhere, anywhere).filter(lambda v: math.hypot(*v) >= 1e-6)
color = st.tuples(unit, unit, unit)
angle = st.one_of(
    st.integers(-360, 360).map(lambda d: math.radians(d)),
    st.floats(min_value=-10.0, max_value=10.0, allow_nan=False),
)


@st.composite
def link_attrs(draw: st.DrawFn) -> LinkAttrs:
    return LinkAttrs(
        shape=draw(st.sampled_from(["capsule", "cylinder"])),
        length=draw(size),
        radius=draw(size),
        density=draw(size),
        friction=draw(non_negative),
        color=draw(color),
        base=draw(st.booleans()),
    )


@st.composite
def joint_attrs(draw: st.DrawFn) -> JointAttrs:
    rotation = draw(angle) or 0.0  # a rotation by (-)0 is canonically +0 about z
    pairs = st.tuples(angle, angle).filter(lambda p: p[0] != p[1])
    limits = draw(st.none() | pairs.map(lambda p: (min(p), max(p))))
    return JointAttrs(
        type=draw(st.sampled_from(["hinge", "fixed", "free"])),
        offset=draw(anywhere),
        rotation_axis=draw(vec) if rotation != 0.0 else (0.0, 0.0, 1.0),
        rotation_angle=rotation,
        axis=draw(vec),
        kp=draw(non_negative),
        kd=draw(non_negative),
        torque=draw(positive),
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


# --- DOT files built from random statements -------------------------------------------------

_NAMES = st.sampled_from(["a", "b", "c", "d"])
_NODE_ATTRS = st.sampled_from(
    ['label="x"', 'label="y"', "shape=capsule", "shape=cylinder", "length=0.3", "radius=0.02",
     'color="0 1 0"', "base=yes", "density=2", "friction=0.1"]
)  # fmt: skip
_EDGE_ATTRS = st.sampled_from(
    ['label="e"', "type=hinge", "type=fixed", "type=none", "type=free", 'id="p"', 'id="q"',
     "mirror=true", 'axis_angle="0 1 0 45"', 'joint_axis="1 0 0"', 'limits="-10 10"',
     'color="0 1 0"', "control_mode=velocity", "kp=0.3", "offset=0.25", "torque=3"]
)  # fmt: skip


def _attr_list(items: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    return st.lists(items, max_size=3).map(lambda xs: f" [{', '.join(xs)}]" if xs else "")


_R_STATEMENT = st.one_of(
    st.tuples(_NAMES, _attr_list(_NODE_ATTRS)).map("".join),
    st.tuples(_NAMES, _NAMES, _attr_list(_EDGE_ATTRS)).map(lambda t: f"{t[0]} -> {t[1]}{t[2]}"),
)
_L_STATEMENT = st.one_of(
    st.tuples(_NAMES, st.sampled_from(["x", "y"])).map(
        lambda t: f'{t[0]} [require_label="{t[1]}"]'
    ),
    st.tuples(_NAMES, _NAMES, st.sampled_from(["", ' [require_label="e"]', ' [id="p"]'])).map(
        lambda t: f"{t[0]} -> {t[1]}{t[2]}"
    ),
)
_DIGRAPH = st.tuples(
    st.lists(_L_STATEMENT, min_size=1, max_size=3).map("; ".join),
    st.lists(_R_STATEMENT, max_size=5).map("; ".join),
)
_SEED = 'digraph seed { subgraph L { s [require_label="x"] } subgraph R { s [label="y"] } }\n'
_DOT_FILES = st.lists(_DIGRAPH, min_size=1, max_size=3).map(
    lambda graphs: (
        _SEED
        + "\n".join(
            f"digraph r{i} {{ subgraph L {{ {lhs} }} subgraph R {{ {rhs} }} }}"
            for i, (lhs, rhs) in enumerate(graphs)
        )
    )
)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_DOT_FILES)
def test_imported_dot_prints_and_compiles_back_equal(text):
    from rgdsl.lang.dot import import_dot

    grammar, diagnostics = import_dot(text, path="random.dot")
    assert (grammar is None) == any(d.is_error for d in diagnostics)
    if grammar is None:
        return
    source = grammar_to_rg(grammar)
    again, diagnostics = lang.compile_source(source, path="random.rg")
    assert again is not None, "\n".join(str(d) for d in diagnostics) + "\n\n" + source
    assert again == grammar, source
    assert again.content_hash == grammar.content_hash
