"""Large but legal grammars compile: no recursion as deep as the input, no quadratic passes.

Each test builds a grammar thousands of items long in one dimension (a ``from`` chain, a
chain of rules, a rule that is one long chain of links) where the compiler used to recurse
once per item (a ``RecursionError`` beyond ~1,000) or to pass over all rules once per rule.
Work is measured by counting calls, never by timing.
"""

from __future__ import annotations

from rgdsl.derive import analysis
from rgdsl.lang import compile_source
from rgdsl.lang.fmt import format_text

LINKS = "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\n"
HEAD = LINKS + "terminal edge joint\n"
N = 1_500  # past Python's default recursion limit of 1,000


def from_chain(n: int) -> str:
    types = "".join(f"link t{i} from t{i + 1} {{ }}\n" for i in range(n))
    return LINKS + types + f"link t{n} {{ length: 0.5 m }}\nrule r: s => t0\n"


def rule_chain(n: int) -> str:
    rules = "".join(f"node n{i}\nrule r{i}: n{i} => n{i + 1}\n" for i in range(n))
    return LINKS + rules + f"node n{n}\nrule first: s => n0\nrule last: n{n} => link\n"


def long_rule(n: int, *, cycle: bool = False) -> str:
    body = "".join(f"    c{i + 1}: link\n    c{i} -> c{i + 1}: joint\n" for i in range(n))
    back = f"    c{n} -> c0: joint\n" if cycle else ""
    return HEAD + f"rule r {{\n  lhs {{ s: s }}\n  rhs {{\n    c0: link\n{body}{back}  }}\n}}\n"


def test_a_from_chain_thousands_deep_compiles_and_inherits() -> None:
    g, diags = compile_source(from_chain(N))
    assert g is not None and [d.code for d in diags] == []
    assert g.rules[0].rhs_nodes[0].label.link.length == 0.5


def test_a_from_cycle_thousands_long_is_one_rg210() -> None:
    text = from_chain(N).replace(f"link t{N} {{ length: 0.5 m }}", f"link t{N} from t0 {{ }}")
    _, diags = compile_source(text)
    assert [d.code for d in diags if d.is_error] == ["RG210"]


def test_a_rule_that_is_one_long_chain_compiles() -> None:
    g, diags = compile_source(long_rule(N))
    assert g is not None and diags == []
    assert len(g.rules[0].rhs_nodes) == N + 1


def test_a_cycle_thousands_of_edges_long_is_found() -> None:
    _, diags = compile_source(long_rule(N, cycle=True))
    assert "RG329" in [d.code for d in diags]


def test_the_analyses_look_at_each_rule_a_bounded_number_of_times(monkeypatch) -> None:
    """A chain of N rules needed N passes over all N rules to find them productive."""
    calls = {"produced": 0, "consumed": 0, "required": 0}
    for name in calls:
        real = getattr(analysis, name)

        def counting(rule, real=real, name=name):
            calls[name] += 1
            return real(rule)

        monkeypatch.setattr(analysis, name, counting)
    g, diags = compile_source(rule_chain(N))
    assert g is not None and diags == []
    rules = len(g.rules)
    assert all(count <= 5 * rules for count in calls.values()), calls


def test_the_formatter_handles_a_deep_from_chain_too() -> None:
    once = format_text(from_chain(N))
    assert format_text(once) == once
