"""The DOT importer reads the original RoboGrammar grammar files into compiled grammars."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st
from shared_data import ORIGINALS, require

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.rule import EdgeLabel, NodeLabel
from rgdsl.diag import GrammarError, Severity
from rgdsl.lang.dot import dot_to_grammar, import_dot, load_dot

CASES = Path(__file__).resolve().parent / "dot_cases"

RULE_COUNTS = {
    "grammar_apr30.dot": 20,
    "grammar_apr30_asym.dot": 20,
    "grammar_apr30_wheel.dot": 21,
    "grammar_jan21.dot": 22,
    "grammar_apr24.dot": 20,
}

APR30_RULES = (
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
)

#: A one-rule prefix that gives toy grammars a start symbol.
SEED = 'digraph seed { subgraph L { s [require_label="s"] } subgraph R { s [label="t"] } }\n'


def original(name: str) -> Path:
    return require(ORIGINALS / name)


@pytest.fixture
def apr30():
    return load_dot(original("grammar_apr30.dot"), name="standard")


def errors_of(text: str, path: str = "case.dot"):
    grammar, diags = import_dot(text, path=path)
    return grammar, [d for d in diags if d.is_error]


def import_findings(text: str):
    """The import's own diagnostics, without the grammar analyses (RG320-RG330) that also
    run on every imported grammar: the one-rule toys here are never complete grammars."""
    grammar, diags = import_dot(text)
    return grammar, [d for d in diags if not "RG320" <= d.code <= "RG330"]


# --- the shipped original grammars ----------------------------------------------------------


@pytest.mark.parametrize("filename", sorted(RULE_COUNTS))
def test_every_original_grammar_imports_with_its_full_rule_count(filename):
    grammar, diags = import_dot(original(filename).read_text(), path=filename)
    assert grammar is not None, [str(d) for d in diags]
    assert len(grammar.rules) == RULE_COUNTS[filename]


@pytest.mark.parametrize("filename", sorted(RULE_COUNTS))
def test_original_grammars_import_without_warnings(filename):
    _, diags = import_dot(original(filename).read_text(), path=filename)
    assert diags == []


def test_apr30_rules_keep_file_order(apr30):
    assert apr30.rule_names == APR30_RULES


def test_apr30_header_follows_the_original_search(apr30):
    assert (apr30.name, apr30.start, apr30.max_steps) == ("standard", "robot", 40)


def test_grammar_name_defaults_to_the_file_stem():
    assert load_dot(original("grammar_apr30_wheel.dot")).name == "grammar_apr30_wheel"


def test_apr30_symbols_are_labels_plus_terminal_link_and_joint(apr30):
    kinds = {(s.name, s.kind, s.terminal) for s in apr30.symbols}
    assert kinds == {
        *((n, "node", False) for n in ("robot", "head", "body", "tail", "limb", "limb_link")),
        ("body_joint", "edge", False),
        ("limb_joint", "edge", False),
        ("link", "node", True),
        ("joint", "edge", True),
    }


def test_symbols_are_in_canonical_order(apr30):
    assert [s.name for s in apr30.symbols] == [
        "body", "head", "limb", "limb_link", "robot", "tail",
        "body_joint", "limb_joint", "link", "joint",
    ]  # fmt: skip


def test_make_body_with_legs_terminalises_the_body_in_place(apr30):
    rule = apr30.rules[2]
    body = rule.rhs_nodes[0]
    assert body.lhs_index == 0
    assert body.label == NodeLabel(
        "link", LinkAttrs("capsule", length=0.15, radius=0.045, density=3.0)
    )


def test_make_body_with_legs_creates_mount_link_and_limb(apr30):
    rule = apr30.rules[2]
    assert [n.label for n in rule.rhs_nodes[1:]] == [
        NodeLabel("link", LinkAttrs("capsule", length=0.1, radius=0.025)),
        NodeLabel("limb_link"),
        NodeLabel("limb"),
    ]


def test_mount_edges_are_a_parallel_pair_the_second_mirrored(apr30):
    first, second = apr30.rules[2].rhs_edges[:2]
    mount = JointAttrs(
        type="fixed", offset=0.5, rotation_axis=(0.0, 1.0, 0.0), rotation_angle=math.pi / 2
    )
    assert (first.source, first.target) == (second.source, second.target) == (0, 1)
    assert first.label == EdgeLabel("joint", mount, mirror=False)
    assert second.label == EdgeLabel("joint", mount, mirror=True)


def test_untyped_unlabelled_edge_is_an_anonymous_connector(apr30):
    assert apr30.rules[2].rhs_edges[3].label == EdgeLabel(None)


def test_acute_lift_joint_rotates_120_degrees_about_z(apr30):
    joint = apr30.rules[17].rhs_edges[0].label.joint
    assert joint.rotation_axis == (0.0, 0.0, 1.0)
    assert joint.rotation_angle == math.radians(120)
    assert joint.axis == (0.0, 0.0, 1.0)


def test_joint_rule_matches_the_labelled_edge_and_keeps_both_ends(apr30):
    rule = apr30.rules[10]
    assert [n.symbol for n in rule.lhs_nodes] == [None, None]
    assert [(e.source, e.target, e.symbol) for e in rule.lhs_edges] == [(0, 1, "body_joint")]
    assert [(n.lhs_index, n.label) for n in rule.rhs_nodes] == [(0, None), (1, None)]
    assert rule.rhs_edges[0].label == EdgeLabel("joint", JointAttrs(type="fixed"))


def test_append_body_preserves_the_parent_edges_by_id(apr30):
    rule = apr30.rules[1]
    assert [n.name for n in rule.lhs_nodes] == ["tail", "parent"]
    assert [(e.source, e.target, e.name) for e in rule.lhs_edges] == [(1, 0, "parent_edges")]
    assert [n.name for n in rule.rhs_nodes] == ["tail", "parent", "body"]  # kept, then created
    preserved = rule.rhs_edges[0]
    assert (preserved.source, preserved.target, preserved.name) == (1, 2, "parent_edges")
    assert preserved.is_preserved


def test_kept_node_with_required_label_takes_its_new_label(apr30):
    tail = apr30.rules[1].rhs_nodes[0]
    assert (tail.lhs_index, tail.label) == (0, NodeLabel("tail"))


def test_kept_node_without_attributes_is_left_unchanged(apr30):
    rule = apr30.rules[5]  # end_limb
    assert [(n.name, n.lhs_index, n.label) for n in rule.rhs_nodes] == [("parent", 1, None)]


def test_wheel_is_a_velocity_controlled_cylinder(apr30):
    grammar = load_dot(original("grammar_apr30_wheel.dot"))
    rule = grammar.rules[20]
    assert rule.name == "end_limb_with_wheel"
    assert rule.rhs_nodes[-1].label.link == LinkAttrs("cylinder", length=0.05, radius=0.1)
    joint = rule.rhs_edges[0].label.joint
    assert (joint.type, joint.axis, joint.control) == ("hinge", (1.0, 0.0, 0.0), "velocity")


def test_jan21_has_head_and_tail_limbs():
    grammar = load_dot(original("grammar_jan21.dot"))
    assert {"make_tail_limb", "make_head_limb"} <= set(grammar.rule_names)
    head_limb = grammar.rule("make_head_limb")
    joint = head_limb.rhs_edges[0].label.joint
    assert (joint.offset, joint.rotation_angle) == (0.0, math.pi)


def test_spans_point_into_the_dot_file(apr30):
    rule = apr30.rules[1]
    assert (rule.span.line, rule.span.column) == (15, 1)
    assert rule.span.path.endswith("grammar_apr30.dot")
    assert rule.lhs_nodes[0].span.line == 17


def test_imported_apr30_equals_the_shipped_standard_grammar(apr30):
    from rgdsl import lang

    standard = lang.load_grammar("standard")
    assert apr30.rules == standard.rules
    assert apr30 == standard
    assert apr30.content_hash == standard.content_hash


# --- the DOT dialect ------------------------------------------------------------------------


@pytest.fixture
def dialect():
    return load_dot(CASES / "dialect.dot")


def test_dialect_keywords_are_case_insensitive_and_strict_is_accepted(dialect):
    assert dialect.rule_names == ("start_rule", "second")


def test_dialect_start_is_the_first_rules_required_label(dialect):
    assert dialect.start == "seed"


def test_node_defaults_apply_to_new_nodes_only(dialect):
    root, a, b, _ = dialect.rules[0].rhs_nodes
    assert root.label.link == LinkAttrs("capsule", length=0.25)  # existed before the default
    assert a.label.link == b.label.link == LinkAttrs("capsule", radius=0.03)


def test_attribute_lists_accumulate_on_one_node(dialect):
    assert dialect.rules[0].rhs_nodes[0].label.link.length == 0.25


def test_edge_chain_with_either_operator_makes_every_edge(dialect):
    edges = dialect.rules[0].rhs_edges
    assert [(e.source, e.target) for e in edges] == [(0, 1), (1, 2), (2, 3)]
    hinge = JointAttrs(type="hinge", offset=0.5, axis=(0.0, 1.0, 0.0))
    assert edges[0].label.joint == edges[1].label.joint == hinge


def test_edge_defaults_combine_with_statement_attributes(dialect):
    assert dialect.rules[0].rhs_edges[2].label.joint == JointAttrs(
        type="fixed", axis=(0.0, 1.0, 0.0)
    )


def test_quoted_ids_unescape_quotes(dialect):
    assert dialect.rules[0].rhs_nodes[3].name == 'tip "x"'


def test_subgraph_as_edge_endpoint_expands_to_its_nodes():
    grammar = dot_to_grammar(
        'digraph fan { subgraph L { s [require_label="s"] } '
        'subgraph R { s [label="s"]; s -> { x [label="t"]; y [label="t"] } [label="e"] } }'
    )
    edges = grammar.rules[0].rhs_edges
    assert [(e.source, e.target, e.label.symbol) for e in edges] == [(0, 1, "e"), (0, 2, "e")]


def test_axis_angle_of_zero_degrees_is_the_identity_rotation():
    grammar = dot_to_grammar(
        SEED + 'digraph j { subgraph L { a -> b [require_label="e"] } '
        'subgraph R { a -> b [type=hinge, axis_angle="0 1 0 0", limits="-30 45"] } }'
    )
    joint = grammar.rules[1].rhs_edges[0].label.joint
    assert (joint.rotation_axis, joint.rotation_angle) == ((0.0, 0.0, 1.0), 0.0)
    assert joint.limits == (math.radians(-30), math.radians(45))


def test_node_in_l_and_r_merges_attributes_into_one_node():
    grammar = dot_to_grammar(
        'digraph m { subgraph L { n [require_label="x"] } subgraph R { n [label="y"] } }'
    )
    assert grammar.rules[0].rhs_nodes[0].label == NodeLabel("y")


def test_lhs_nodes_follow_first_appearance_and_created_nodes_follow_kept_ones():
    grammar = dot_to_grammar(
        'digraph o { subgraph R { new1 [label="q"]; b; a [label="p"] } '
        'subgraph L { a [require_label="p"]; b } }'
    )
    rule = grammar.rules[0]
    assert [n.name for n in rule.lhs_nodes] == ["b", "a"]
    assert [n.name for n in rule.rhs_nodes] == ["b", "a", "new1"]


# --- malformed input ------------------------------------------------------------------------


def test_truncated_digraph_in_the_middle_is_an_error_at_that_digraph():
    path = CASES / "truncated_middle.dot"
    grammar, errors = errors_of(path.read_text(), str(path))
    assert grammar is None  # never a silently shortened rule list
    assert [(d.code, d.span.line, d.span.column) for d in errors] == [("RG150", 7, 1)]
    assert "'broken'" in errors[0].message


def test_load_dot_raises_grammar_error_with_located_diagnostics():
    with pytest.raises(GrammarError) as info:
        load_dot(CASES / "truncated_middle.dot")
    assert "truncated_middle.dot:7:1: error[RG150]" in str(info.value)
    assert info.value.diagnostics[0].span.line == 7


def test_missing_subgraph_r_is_an_error_at_the_digraph():
    _, errors = errors_of((CASES / "missing_r.dot").read_text())
    assert [(d.code, d.span.line) for d in errors] == [("RG155", 1)]
    assert "'R'" in errors[0].message


def test_unknown_attribute_is_a_located_warning_with_a_hint():
    grammar, diags = import_dot((CASES / "unknown_attribute.dot").read_text())
    assert grammar is not None
    (warning,) = diags
    assert (warning.code, warning.severity) == ("RG159", Severity.WARNING)
    assert (warning.span.line, warning.span.column) == (3, 37)
    assert "'length'" in warning.help


def test_misspelt_joint_type_is_an_error_with_did_you_mean():
    _, errors = errors_of((CASES / "bad_joint_type.dot").read_text())
    (error,) = errors
    assert (error.code, error.span.line, error.span.column) == ("RG160", 3, 38)
    assert "'hing'" in error.message
    assert error.help == "did you mean 'hinge'?"


def test_malformed_number_is_an_error():
    _, errors = errors_of(
        'digraph r { subgraph L { a [require_label="a"] } subgraph R { a [shape=capsule, '
        "length=long] } }"
    )
    assert [d.code for d in errors] == ["RG160"]


def test_values_the_rg_language_rejects_are_errors():
    _, errors = errors_of(
        'digraph r { subgraph L { a [require_label="a"] } subgraph R { a [shape=capsule, '
        'radius=0, color="255 0 0"] } }'
    )
    assert [d.code for d in errors] == ["RG160", "RG160"]
    assert "at least 0.001" in errors[0].message


def test_vector_with_wrong_arity_is_an_error():
    _, errors = errors_of(
        'digraph r { subgraph L { a -> b [require_label="e"] } '
        'subgraph R { a -> b [type=hinge, joint_axis="1 0"] } }'
    )
    assert [d.code for d in errors] == ["RG160"]
    assert "expected 3 numbers" in errors[0].message


def test_node_in_neither_subgraph_is_an_error():
    _, errors = errors_of(
        'digraph r { stray; subgraph L { a [require_label="a"] } subgraph R { a [label="a"] } }'
    )
    assert [(d.code, d.span.column) for d in errors] == [("RG156", 13)]


def test_edge_in_both_subgraphs_is_an_error():
    _, errors = errors_of(
        'digraph r { subgraph L { a [require_label="a"]; subgraph R { a -> b } } subgraph R {} }'
    )
    assert "RG157" in [d.code for d in errors]


def test_edge_in_neither_subgraph_is_an_error():
    _, errors = errors_of(
        'digraph r { subgraph L { a [require_label="a"] } subgraph R { a [label="a"] } a -> a }'
    )
    assert [d.code for d in errors] == ["RG156"]
    assert "edge" in errors[0].message


def test_unpaired_edge_id_warns_that_the_edge_is_not_preserved():
    grammar, diags = import_findings(
        'digraph r { subgraph L { t [require_label="t"]; p -> t [id="old"] } '
        'subgraph R { t [label="t"]; p } }'
    )
    assert grammar is not None
    assert [(d.code, d.severity) for d in diags] == [("RG166", Severity.WARNING)]


def test_unpaired_r_edge_id_is_dropped_so_the_edge_is_plainly_created():
    grammar, diags = import_findings(
        'digraph r { subgraph L { t [require_label="t"] } '
        'subgraph R { t [label="t"]; n [label="t"]; t -> n [id="new"] } }'
    )
    assert [d.code for d in diags] == ["RG166"]
    edge = grammar.rules[0].rhs_edges[0]
    assert (edge.name, edge.label) == (None, EdgeLabel(None))


def test_empty_l_is_an_error():
    _, errors = errors_of(SEED + 'digraph r { subgraph L { } subgraph R { n [label="t"] } }')
    assert [(d.code, d.span.line) for d in errors] == [("RG167", 2)]


def test_default_name_is_the_stem_made_an_identifier(tmp_path):
    path = tmp_path / "my-robots.dot"
    path.write_text(SEED)
    assert load_dot(path).name == "my_robots"


def test_duplicate_edge_id_within_one_side_is_an_error():
    _, errors = errors_of(
        'digraph r { subgraph L { t [require_label="t"]; p -> t [id="e"]; q -> t [id="e"] } '
        'subgraph R { t [label="t"]; p; q } }'
    )
    assert [d.code for d in errors] == ["RG158"]


def test_duplicate_rule_name_is_an_error():
    rule = 'digraph r { subgraph L { a [require_label="a"] } subgraph R { a [label="b"] } }\n'
    _, errors = errors_of(rule + rule)
    assert [(d.code, d.span.line) for d in errors] == [("RG153", 2)]


def test_created_node_without_label_or_shape_is_an_error():
    _, errors = errors_of(
        'digraph r { subgraph L { a [require_label="a"] } subgraph R { a [label="a"]; b } }'
    )
    assert [d.code for d in errors] == ["RG161"]


def test_kept_node_modified_without_required_label_warns():
    grammar, diags = import_findings(
        'digraph r { subgraph L { a [require_label="a"]; a -> b } '
        'subgraph R { a [label="a"]; b [shape=capsule] } }'
    )
    assert grammar is not None
    assert [(d.code, d.severity) for d in diags] == [("RG162", Severity.WARNING)]


def test_label_clashing_with_a_terminal_symbol_is_an_error():
    _, errors = errors_of(
        'digraph r { subgraph L { a [require_label="a"] } subgraph R { a [label="link"] } }'
    )
    assert [(d.code, d.span.column) for d in errors] == [("RG165", 66)]


def test_label_of_a_terminal_link_is_dropped_with_a_warning_and_declares_no_symbol():
    grammar, diags = import_dot(
        'digraph r { subgraph L { a [require_label="a"] } '
        'subgraph R { a [shape=capsule, label="finished"] } }'
    )
    assert [d.code for d in diags] == ["RG163"]
    assert "finished" not in {s.name for s in grammar.symbols}


def test_trailing_junk_is_an_error_not_ignored():
    rule = 'digraph r { subgraph L { a [require_label="a"] } subgraph R { a [label="b"] } }\n'
    _, errors = errors_of(rule + "oops\n")
    assert [(d.code, d.span.line) for d in errors] == [("RG150", 2)]


def test_unreadable_file_is_a_grammar_error(tmp_path):
    path = tmp_path / "latin1.dot"
    path.write_bytes(b"digraph r { \xff }")
    with pytest.raises(GrammarError, match="not valid UTF-8"):
        load_dot(path)


def test_file_without_digraphs_is_an_error():
    _, errors = errors_of("// nothing here\n")
    assert [d.code for d in errors] == ["RG152"]


def test_unterminated_string_is_an_error():
    _, errors = errors_of('digraph r { subgraph L { a [require_label="a] } }')
    assert errors[0].code == "RG150"
    assert "unterminated string" in errors[0].message


def test_ports_are_reported_as_unsupported():
    _, errors = errors_of(
        'digraph r { subgraph L { a:n [require_label="a"] } subgraph R { a [label="b"] } }'
    )
    assert "RG151" in [d.code for d in errors]


def test_every_broken_digraph_is_reported_not_only_the_first():
    bad = 'digraph {name} {{ subgraph L {{ a [require_label="a"] }} }}\n'
    _, errors = errors_of(bad.format(name="one") + bad.format(name="two"))
    assert [(d.code, d.span.line) for d in errors] == [("RG155", 1), ("RG155", 2)]


# --- rgc import-dot -------------------------------------------------------------------------


def run_cli(*args: str):
    from rgdsl.cli.main import main

    return CliRunner().invoke(main, ["import-dot", *args])


def test_cli_prints_rg_source_to_stdout():
    result = run_cli(str(CASES / "dialect.dot"), "--name", "dialect")
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("rg 1\n")
    assert "grammar dialect\n" in result.stdout


def test_cli_writes_the_output_file(tmp_path):
    out = tmp_path / "out.rg"
    result = run_cli(str(CASES / "dialect.dot"), "-o", str(out))
    assert result.exit_code == 0, result.output
    assert "rule second {" in out.read_text()


def test_cli_reports_located_errors_and_exits_1():
    result = run_cli(str(CASES / "bad_joint_type.dot"))
    assert result.exit_code == 1
    assert "bad_joint_type.dot:3:38: error[RG160]:" in result.stderr


DOT_PIECES = [
    "digraph", "subgraph", "strict", "graph", "node", "edge", "L", "R", "a", "b", "{", "}",
    "[", "]", ";", ",", "=", "->", "--", '"x"', "0.5", "-1", "label", "require_label",
    "shape", "capsule", "type", "hinge", "id", "axis_angle", '"0 1 0 90"', "/*", "*/", "//",
    "#", "\n", " ", ":", '"', "mirror", "true",
]  # fmt: skip


@settings(max_examples=150, deadline=None)
@given(st.lists(st.sampled_from(DOT_PIECES), max_size=60).map(" ".join))
def test_any_text_gives_a_grammar_or_diagnostics_never_a_crash(text):
    grammar, diags = import_dot(text, path="fuzz.dot")
    assert (grammar is None) == any(d.is_error for d in diags)
    assert all(d.span is None or d.span.line >= 1 for d in diags)
