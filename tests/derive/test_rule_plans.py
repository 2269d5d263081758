"""The matcher's and the rewriter's per-rule plans are kept on the rule (``Rule.derived``):
built once per rule, gone with it, and never handed to another rule."""

from __future__ import annotations

import gc
import pickle
import weakref
from dataclasses import replace

from rgdsl.derive import apply_rule, first_applicable_match, initial_graph
from rgdsl.lang import compile_source

SOURCE = (
    "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\nterminal edge joint\n"
    "link a { length: 0.1 m }\njoint j { type: hinge }\n"
    "rule r { lhs { x: s } rhs { x: a  y: a  x -> y: j } }\n"
)


def grammar():
    g, diags = compile_source(SOURCE)
    assert g is not None, [str(d) for d in diags]
    return g


def derive_once(g, rule):
    G = initial_graph(g)
    return apply_rule(G, rule, first_applicable_match(rule, G))


def test_a_plan_is_built_once_per_rule() -> None:
    rule = grammar().rules[0]
    calls = []

    def build(r):
        calls.append(r)
        return object()

    assert rule.derived(build) is rule.derived(build)
    assert calls == [rule]


def test_a_dropped_rule_leaves_no_plan_behind() -> None:
    """A table keyed by id(rule) kept every rule ever matched alive (and could hand a new rule
    at a reused id the old one's plan)."""
    g = grammar()
    rule = replace(g.rules[0], name="fresh")  # a rule object nothing else holds
    derive_once(g, rule)
    alive = weakref.ref(rule)
    del rule
    gc.collect()
    assert alive() is None


def test_equal_rules_each_get_their_own_plan_and_rewrite_alike() -> None:
    g = grammar()
    rule, twin = g.rules[0], replace(g.rules[0])
    assert rule == twin and rule is not twin
    a, b = derive_once(g, rule), derive_once(g, twin)
    assert sorted(a.nodes(data="label")) == sorted(b.nodes(data="label"))


def test_a_pickled_rule_carries_no_plan_and_is_equal() -> None:
    g = grammar()
    rule = g.rules[0]
    derive_once(g, rule)
    again = pickle.loads(pickle.dumps(rule))
    assert again == rule and hash(again) == hash(rule)
    assert len(pickle.dumps(rule)) == len(pickle.dumps(replace(rule)))
