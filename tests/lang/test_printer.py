"""grammar_to_rg prints compiled grammars as canonical .rg source that compiles back equal."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from shared_data import ORIGINALS, require

from rgdsl import lang
from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.grammar import ComponentType, Grammar, Symbol
from rgdsl.derive.rule import (
    EdgeLabel,
    NodeLabel,
    PatternEdge,
    PatternNode,
    RhsEdge,
    RhsNode,
    Rule,
)
from rgdsl.diag import GrammarError
from rgdsl.lang.dot import load_dot
from rgdsl.lang.printer import format_angle, format_number, grammar_to_rg

CASES = Path(__file__).resolve().parent / "dot_cases"
ORIGINAL_FILES = (
    "grammar_apr24.dot",
    "grammar_apr30.dot",
    "grammar_apr30_asym.dot",
    "grammar_apr30_wheel.dot",
    "grammar_jan21.dot",
)

SYMBOLS = (  # in the compiler's canonical order
    Symbol("limb", "node", False),
    Symbol("seed", "node", False),
    Symbol("limb_joint", "edge", False),
    Symbol("link", "node", True),
    Symbol("joint", "edge", True),
)
CAPSULE = LinkAttrs(length=0.2, radius=0.03)
HINGE = JointAttrs(type="hinge", rotation_axis=(0.0, 1.0, 0.0), rotation_angle=math.pi / 2)


def grammar_of(*rules: Rule, symbols: tuple[Symbol, ...] = SYMBOLS) -> Grammar:
    return Grammar("toy", "seed", 40, symbols, rules)


def node_rule(name: str, target: NodeLabel) -> Rule:
    return Rule(name, (PatternNode("seed", "seed"),), (), (RhsNode("seed", 0, target),), ())


def edge_rule(name: str, target: EdgeLabel) -> Rule:
    return Rule(
        name,
        (PatternNode("parent", None), PatternNode("child", None)),
        (PatternEdge(0, 1, "limb_joint"),),
        (RhsNode("parent", 0), RhsNode("child", 1)),
        (RhsEdge(0, 1, target),),
    )


def grow_rule(*edges: RhsEdge) -> Rule:
    return Rule(
        "make_grow",
        (PatternNode("seed", "seed"),),
        (),
        (RhsNode("seed", 0), RhsNode("leg", None, NodeLabel("limb"))),
        edges,
    )


def compile_source():
    return lang.compile_source


def recompile(text: str, path: str = "<printed>") -> Grammar:
    grammar, diagnostics = compile_source()(text, path=path)
    assert grammar is not None, "\n".join(str(d) for d in diagnostics) + "\n\n" + text
    return grammar


def original(name: str) -> Path:
    return require(ORIGINALS / name)


# --- numbers and angles ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (3.0, "3"),
        (0.15, "0.15"),
        (-0.5, "-0.5"),
        (1e-05, "1e-05"),
        (0.1 + 0.2, "0.30000000000000004"),
    ],
)
def test_numbers_print_as_their_shortest_exact_text(value, text):
    assert format_number(value) == text
    assert float(text) == value


@pytest.mark.parametrize("degrees", [90, -90, 120, 60, -60, 180, 45, 1.5])
def test_angles_that_came_from_degrees_print_in_degrees(degrees):
    text = format_angle(math.radians(degrees))
    assert text.endswith(" deg")
    assert math.radians(float(text.split()[0])) == math.radians(degrees)


def test_angles_without_an_exact_degree_form_print_in_radians():
    assert format_angle(1.0) == "1 rad"


# --- layout ---------------------------------------------------------------------------------


def test_output_starts_with_the_version_pragma_and_header():
    text = grammar_to_rg(grammar_of(node_rule("make_leaf", NodeLabel("link", CAPSULE))))
    assert text.splitlines()[:5] == ["rg 1", "", "grammar toy", "start seed", "max_steps 40"]


def test_comment_goes_under_the_pragma():
    text = grammar_to_rg(grammar_of(node_rule("r", NodeLabel("limb"))), comment="from x.dot")
    assert text.splitlines()[:2] == ["rg 1", "# from x.dot"]


def test_symbols_are_declared_in_grammar_order_by_kind():
    text = grammar_to_rg(grammar_of(node_rule("r", NodeLabel("limb"))))
    assert "node limb, seed\nedge limb_joint\nterminal node link\nterminal edge joint\n" in text


def test_node_refinement_prints_as_one_line_with_a_synthesised_type():
    text = grammar_to_rg(grammar_of(node_rule("make_leaf", NodeLabel("link", CAPSULE))))
    assert "link leaf { length: 0.2 m, radius: 0.03 m }" in text
    assert "rule make_leaf: seed => leaf" in text


def test_edge_refinement_prints_as_one_line():
    text = grammar_to_rg(grammar_of(edge_rule("make_bend", EdgeLabel("joint", HINGE))))
    assert "joint bend { type: hinge, rotation: 90 deg about [0, 1, 0] }" in text
    assert "rule make_bend: limb_joint => bend" in text


def test_refinement_to_a_nonterminal_uses_the_symbol():
    text = grammar_to_rg(grammar_of(node_rule("r", NodeLabel("limb"))))
    assert "rule r: seed => limb" in text


def test_identical_attributes_share_one_type():
    grammar = grammar_of(
        node_rule("make_a", NodeLabel("link", CAPSULE)),
        node_rule("make_b", NodeLabel("link", CAPSULE)),
    )
    text = grammar_to_rg(grammar)
    assert text.count("link a {") == 1
    assert "link b" not in text
    assert "rule make_b: seed => a" in text


def test_declared_type_names_are_kept_even_for_equal_attributes():
    grammar = Grammar(
        "toy",
        "seed",
        40,
        SYMBOLS,
        (
            node_rule("r1", NodeLabel("link", CAPSULE, type_name="mount")),
            node_rule("r2", NodeLabel("link", CAPSULE, type_name="segment")),
        ),
        types=(
            ComponentType("mount", "node", "link", CAPSULE),
            ComponentType("segment", "node", "link", CAPSULE),
        ),
    )
    text = grammar_to_rg(grammar)
    assert "rule r1: seed => mount\nrule r2: seed => segment\n" in text


def test_type_whose_first_name_is_taken_is_named_after_a_later_use():
    def make_leg(rule_name: str, attrs: LinkAttrs) -> Rule:
        return Rule(
            rule_name,
            (PatternNode("seed", "seed"),),
            (),
            (RhsNode("seed", 0), RhsNode("leg", None, NodeLabel("link", attrs))),
            (RhsEdge(0, 1, EdgeLabel(None)),),
        )

    grammar = grammar_of(
        make_leg("grow_long", LinkAttrs(length=0.5)),
        make_leg("grow_short", CAPSULE),  # "leg" is taken by now
        node_rule("make_stub", NodeLabel("link", CAPSULE)),
    )
    text = grammar_to_rg(grammar)
    assert "link leg { length: 0.5 m }" in text
    assert "link stub { length: 0.2 m, radius: 0.03 m }" in text  # not leg_2
    assert "rule make_stub: seed => stub" in text


def test_created_nodes_sharing_a_type_give_it_their_common_name():
    rule = Rule(
        "make_pair",
        (PatternNode("seed", "seed"),),
        (),
        (
            RhsNode("seed", 0),
            RhsNode("arm_l", None, NodeLabel("link", CAPSULE)),
            RhsNode("arm_r", None, NodeLabel("link", CAPSULE)),
        ),
        (RhsEdge(0, 1, EdgeLabel(None)), RhsEdge(0, 2, EdgeLabel(None))),
    )
    text = grammar_to_rg(grammar_of(rule))
    assert "link arm {" in text
    assert "arm_l: arm\n" in text and "arm_r: arm\n" in text


def test_rule_indices_annotate_every_rule():
    grammar = grammar_of(
        grow_rule(RhsEdge(0, 1, EdgeLabel(None))), node_rule("make_leaf", NodeLabel("limb"))
    )
    text = grammar_to_rg(grammar, rule_indices=True)
    assert "# r0\nrule make_grow {" in text
    assert "rule make_leaf: seed => limb  # r1\n" in text


def test_only_non_default_attributes_are_printed_with_units():
    attrs = JointAttrs(type="fixed", torque=2.5, control="velocity", limits=(-math.pi / 4, 0.0))
    text = grammar_to_rg(grammar_of(edge_rule("make_j", EdgeLabel("joint", attrs))))
    assert (
        "joint j { type: fixed, torque: 2.5 N*m, control: velocity, limits: [-45 deg, 0 deg] }"
        in text
    )


def test_parallel_pair_with_mirrored_second_prints_as_mirrored():
    label = EdgeLabel("limb_joint")
    rule = grow_rule(RhsEdge(0, 1, label), RhsEdge(0, 1, EdgeLabel("limb_joint", mirror=True)))
    text = grammar_to_rg(grammar_of(rule))
    assert "    seed -> leg: limb_joint mirrored\n" in text
    assert text.count("seed -> leg") == 1


def test_single_mirrored_edge_prints_the_mirror_attribute():
    rule = grow_rule(RhsEdge(0, 1, EdgeLabel("limb_joint", mirror=True)))
    assert "    seed -> leg: limb_joint { mirror: true }\n" in grammar_to_rg(grammar_of(rule))


def test_anonymous_connector_edge_prints_without_a_symbol():
    rule = grow_rule(RhsEdge(0, 1, EdgeLabel(None)))
    assert "    seed -> leg\n" in grammar_to_rg(grammar_of(rule))


def test_full_rule_declares_nodes_before_edges_and_names_preserved_edges():
    rule = Rule(
        "append",
        (PatternNode("tail", "limb"), PatternNode("parent", None)),
        (PatternEdge(1, 0, None, "parent_edges"),),
        (
            RhsNode("tail", 0, NodeLabel("limb")),
            RhsNode("parent", 1),
            RhsNode("mid", None, NodeLabel("limb")),
        ),
        (RhsEdge(1, 2, None, "parent_edges"), RhsEdge(2, 0, EdgeLabel("limb_joint"))),
    )
    text = grammar_to_rg(grammar_of(rule))
    assert (
        "rule append {\n"
        "  lhs {\n    tail: limb\n    parent\n    parent -> tail as parent_edges\n  }\n"
        "  rhs {\n    tail: limb\n    parent\n    mid: limb\n"
        "    parent -> mid as parent_edges\n    mid -> tail: limb_joint\n  }\n}\n"
    ) in text


def test_keyword_local_names_are_renamed():
    rule = Rule(
        "make_link",
        (PatternNode("seed", "seed"),),
        (),
        (RhsNode("seed", 0), RhsNode("link", None, NodeLabel("link", CAPSULE))),
        (RhsEdge(0, 1, EdgeLabel(None)),),
    )
    text = grammar_to_rg(grammar_of(rule))
    assert "link_node: " in text
    assert "seed -> link_node" in text


def test_rule_name_that_is_not_an_identifier_is_a_grammar_error():
    with pytest.raises(GrammarError, match="not an identifier"):
        grammar_to_rg(grammar_of(node_rule("make-leaf", NodeLabel("limb"))))


def test_printed_apr30_uses_refinement_sugar_for_every_refinement():
    text = grammar_to_rg(load_dot(original("grammar_apr30.dot"), name="standard"))
    assert text.count("\nrule ") == 20
    assert "rule make_body_without_legs: body => " in text
    assert "rule make_acute_lift_limb_joint: limb_joint => acute_lift_limb_joint" in text
    assert "body -> limb_mount: limb_mount_joint mirrored" in text


# --- round trips through the .rg compiler ---------------------------------------------------


@pytest.mark.parametrize("filename", ORIGINAL_FILES)
def test_original_grammar_round_trips_through_rg(filename):
    imported = load_dot(original(filename))
    again = recompile(grammar_to_rg(imported))
    assert again.rules == imported.rules
    assert again == imported
    assert again.content_hash == imported.content_hash


def test_dialect_case_round_trips_through_rg():
    imported = load_dot(CASES / "dialect.dot")
    assert recompile(grammar_to_rg(imported)) == imported


def test_toy_grammar_with_every_printed_construct_round_trips():
    attrs = JointAttrs(
        type="hinge",
        offset=0.25,
        kp=0.2,
        kd=0.1,
        torque=2.0,
        control="velocity",
        limits=(math.radians(-30), math.radians(45)),
        color=(0.0, 0.5, 0.0),
        axis=(1.0, 0.0, 0.0),
    )
    link = LinkAttrs(
        "cylinder",
        length=0.05,
        radius=0.1,
        density=2.5,
        friction=0.5,
        color=(0.1, 0.2, 0.3),
        base=True,
    )
    grammar = grammar_of(
        grow_rule(
            RhsEdge(0, 1, EdgeLabel("limb_joint")),
            RhsEdge(0, 1, EdgeLabel("limb_joint", mirror=True)),
            RhsEdge(0, 1, EdgeLabel(None)),
        ),
        node_rule("make_wheel", NodeLabel("link", link)),
        edge_rule("make_motor", EdgeLabel("joint", attrs)),
    )
    assert recompile(grammar_to_rg(grammar)) == grammar


def test_standard_rg_prints_back_to_an_equal_grammar():
    standard = lang.load_grammar("standard")
    text = grammar_to_rg(standard)
    assert "rule make_body_without_legs: body => body_segment" in text  # keeps type names
    assert recompile(text) == standard


@pytest.mark.parametrize("filename", ORIGINAL_FILES)
def test_printed_source_is_already_in_rgc_fmt_canonical_form(filename):
    grammar = load_dot(original(filename))
    text = grammar_to_rg(grammar, comment="imported", rule_indices=True)
    assert lang.format_source(text) == text


@pytest.mark.parametrize("filename", ORIGINAL_FILES)
def test_printed_source_compiles_without_warnings(filename):
    text = grammar_to_rg(load_dot(original(filename)))
    _, diagnostics = compile_source()(text, path="printed.rg")
    assert [str(d) for d in diagnostics] == []
