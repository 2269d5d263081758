"""``Rule.refinement``: the one test of "this rule is a one-line refinement", which the printer
(one line back) and the design counter (a free choice of labels) both use."""

from __future__ import annotations

from rgdsl.derive.rule import EdgeLabel, NodeLabel
from rgdsl.lang import compile_source

HEAD = (
    "rg 1\ngrammar g\nstart s\nnode s\nedge e\nterminal node link\nterminal edge joint\n"
    "link a { length: 0.1 m }\njoint j { type: hinge }\n"
    "rule grow { lhs { x: s } rhs { x: s  y: s  x -> y: e } }\n"
)


def rules(body: str):
    grammar, diags = compile_source(HEAD + body)
    assert grammar is not None, [str(d) for d in diags]
    return {r.name: r for r in grammar.rules}


def test_a_node_refinement_gives_its_symbol_and_target() -> None:
    rule = rules("rule r: s => a\n")["r"]
    symbol, target = rule.refinement
    assert symbol == "s" and isinstance(target, NodeLabel) and target.link.length == 0.1


def test_an_edge_refinement_gives_its_symbol_and_target() -> None:
    rule = rules("rule r: e => j\n")["r"]
    symbol, target = rule.refinement
    assert symbol == "e" and isinstance(target, EdgeLabel) and target.joint.type == "hinge"


def test_a_block_rule_equal_to_the_expansion_is_one_too() -> None:
    block = rules("rule r { lhs { p  c  p -> c: e } rhs { p  c  p -> c: j } }\n")["r"]
    assert block.refinement == rules("rule r: e => j\n")["r"].refinement


def test_rules_that_do_more_than_retype_are_not_refinements() -> None:
    found = rules(
        "rule mirror { lhs { p  c  p -> c: e } rhs { p  c  p -> c: j { mirror: true } } }\n"
        "rule turned { lhs { p  c  p -> c: e } rhs { p  c  c -> p: j } }\n"
        "rule adds { lhs { x: s } rhs { x: a  y: a  x -> y: j } }\n"
    )
    assert found["grow"].refinement is None
    assert all(found[name].refinement is None for name in ("mirror", "turned", "adds"))
