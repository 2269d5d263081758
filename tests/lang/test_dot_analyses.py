"""An imported DOT grammar gets the same grammar analyses (RG320-RG330) as a ``.rg`` file.

The analyses work on the compiled grammar (:mod:`rgdsl.derive.analysis`), so where the
grammar came from must not change what they find: the DOT import and the ``.rg`` text printed
from it report the same findings.
"""

from __future__ import annotations

from rgdsl.diag import Severity
from rgdsl.lang import compile_source
from rgdsl.lang.dot import import_dot
from rgdsl.lang.printer import grammar_to_rg

#: ``robot`` grows a ``limb``, which no rule rewrites (RG320, and the start symbol with it);
#: ``shrink`` needs a ``bud`` that no rule makes (RG323).
FLAWED = """
digraph grow {
  subgraph L { r [require_label="robot"] }
  subgraph R { r [label="robot"]; l [label="limb"]; r -> l [type=hinge] }
}
digraph shrink {
  subgraph L { b [require_label="bud"] }
  subgraph R { b [shape=capsule, length=0.1] }
}
"""

#: A rule whose new edges go round in a circle (RG329).
CYCLE = """
digraph loop {
  subgraph L { r [require_label="robot"] }
  subgraph R {
    r [shape=capsule, length=0.1]; a [shape=capsule, length=0.1]
    r -> a [type=fixed]; a -> r [type=fixed]
  }
}
"""


def _codes(text: str) -> list[str]:
    grammar, diags = import_dot(text, path="flawed.dot")
    assert grammar is not None, [str(d) for d in diags]
    return sorted(d.code for d in diags)


def test_an_unproductive_symbol_and_a_rule_that_can_never_match_are_reported() -> None:
    codes = _codes(FLAWED)
    assert codes.count("RG320") == 2  # limb, and robot, which only ever makes limbs
    assert "RG323" in codes


def test_a_rule_that_makes_a_cycle_is_reported() -> None:
    assert "RG329" in _codes(CYCLE)


def test_the_findings_are_warnings_located_in_the_dot_file() -> None:
    grammar, diags = import_dot(FLAWED, path="flawed.dot")
    findings = [d for d in diags if d.code.startswith("RG32")]
    assert grammar is not None and findings
    assert all(d.severity is Severity.WARNING for d in findings)
    assert all(d.span is not None and d.span.path == "flawed.dot" for d in findings)
    shrink = next(d for d in findings if d.code == "RG323")
    assert shrink.span is not None and shrink.span.line == 6  # `digraph shrink`


def test_the_terminals_every_dot_grammar_has_are_not_unused_declarations() -> None:
    grammar, diags = import_dot(CYCLE.replace("type=fixed", "label=tie"), path="g.dot")
    assert grammar is not None and "joint" in {s.name for s in grammar.symbols}
    assert "RG325" not in [d.code for d in diags]


def test_dot_and_the_rg_printed_from_it_get_the_same_findings() -> None:
    for text in (FLAWED, CYCLE):
        grammar, dot_diags = import_dot(text, path="g.dot")
        assert grammar is not None
        _, rg_diags = compile_source(grammar_to_rg(grammar), path="g.rg")
        assert sorted(d.code for d in dot_diags) == sorted(d.code for d in rg_diags)
