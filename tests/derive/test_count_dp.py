"""Counting by generating polynomials: equal to the exact state search, and fast at 40 steps."""

from __future__ import annotations

import pytest
from derive_fixtures import compiled_standard

from rgdsl.derive import derive
from rgdsl.derive.count import count_designs
from rgdsl.derive.count_dp import NotDecomposableError, count_designs_dp
from rgdsl.lang.compile import compile_source

SHIPPED = ["standard", "simple", "asymmetric", "wheel", "headtail"]


def shipped(name: str):
    compiled_standard()  # skip while the compiler is missing
    from rgdsl.lang import load_grammar

    return load_grammar(name)


def grammar_from(text: str):
    grammar, diags = compile_source(text)
    assert grammar is not None, diags
    return grammar


def dp(grammar, n: int):
    return count_designs_dp(grammar, n, verify_steps=0)


def unbounded_state_search(grammar, n: int):
    # The reference the slow checks compare with must run to the end: its default limit of
    # stored states (DEFAULT_MAX_STATES) guards `rgc count`, and headtail needs more at 9 steps.
    return count_designs(grammar, n, max_states=None)


@pytest.mark.parametrize("name", SHIPPED)
@pytest.mark.parametrize("n", range(0, 8))
def test_shipped_counts_equal_the_state_search(name: str, n: int) -> None:
    grammar = shipped(name)
    assert dp(grammar, n).by_steps == count_designs(grammar, n).by_steps


def test_standard_counts_by_links_equal_the_state_search() -> None:
    grammar = shipped("standard")
    states = count_designs(grammar, 8, keep_derivations=True)
    by: dict[tuple[int, int], int] = {}
    for steps in states.designs.values():
        key = (len(steps), len(derive(grammar, steps)))
        by[key] = by.get(key, 0) + 1
    assert dp(grammar, 8).by_steps_links == by


def test_standard_forty_steps_follow_the_step_accounting() -> None:
    # One bare segment costs 4 steps; every further 3 steps add either a segment behind one
    # of 4 body joints or one more link to some leg pair (2 link types x 6 limb joints), so
    # 16^m designs need exactly 4 + 3m steps (generating function x^4 / (1 - 16 x^3)).
    result = dp(shipped("standard"), 40)
    assert result.by_steps == {4 + 3 * m: 16**m for m in range(13)}
    assert result.count == sum(16**m for m in range(13)) == 300_239_975_158_033


def _series(
    link_types: int,
    limb_joints: int,
    *,
    wheel: bool = False,
    asym: bool = False,
    ends: bool = False,
) -> list[int]:
    """The shipped grammars' counts by minimal steps, from their rules worked out by hand."""
    n = 40

    def mul(a: list[int], b: list[int]) -> list[int]:
        out = [0] * (n + 1)
        for i, x in enumerate(a):
            for j in range(n + 1 - i):
                out[i + j] += x * b[j]
        return out

    def add(*ps: list[int]) -> list[int]:
        return [sum(t) for t in zip(*ps, strict=True)]

    def mono(c: int, k: int) -> list[int]:
        return [c if i == k else 0 for i in range(n + 1)]

    def fix(f) -> list[int]:
        p = [0] * (n + 1)
        for _ in range(n + 1):
            p = f(p)
        return p

    c = link_types * limb_joints
    # a limb ends (end_limb, or also end_limb_with_wheel) or grows a link and a joint
    limb = fix(lambda p: add(mono(2 if wheel else 1, 1), mul(mono(c, 3), p)))
    leg = mul(mono(c, 2), limb)  # the first limb_link and limb_joint, then the limb
    if asym:
        leg = mul(leg, leg)  # left and right chains derive independently
    body = add(mono(1, 1), mul(mono(1, 1), leg))  # without or with legs
    # end_head / end_tail; headtail can grow a limb there instead
    end = add(mono(1, 1), mul(mono(1, 1), leg)) if ends else mono(1, 1)
    # append_body moves the tail's incoming joint onto the new segment: 4 body joints
    tail = fix(lambda p: add(end, mul(mul(mono(4, 2), body), p)))
    return mul(mul(mono(1, 1), end), mul(body, tail))  # make_robot, head, first body, tail


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("standard", _series(2, 6)),
        ("simple", _series(1, 5)),
        ("asymmetric", _series(2, 6, asym=True)),
        ("wheel", _series(2, 6, wheel=True)),
        ("headtail", _series(2, 6, ends=True)),
    ],
)
def test_forty_step_counts_equal_the_hand_derived_series(name: str, expected: list[int]) -> None:
    result = dp(shipped(name), 40)
    assert [result.by_steps.get(k, 0) for k in range(41)] == expected


def test_count_within_a_smaller_budget_is_the_smaller_count() -> None:
    grammar = shipped("wheel")
    assert dp(grammar, 40).count_within(19) == dp(grammar, 19).count


def test_verification_runs_the_state_search() -> None:
    assert count_designs_dp(shipped("standard"), 40, verify_steps=5).verified_up_to == 5


def test_toy_grammar_that_rewrites_terminals_is_refused(toy) -> None:
    with pytest.raises(NotDecomposableError, match="terminal symbol"):
        dp(toy, 5)


HEADER = """rg 1
grammar g
start s
node s, a, t, leg
edge e
terminal node link
terminal edge joint
link l1 { length: 0.1 m }
link l2 { length: 0.2 m }
link l3 { length: 0.3 m }
joint j1 { type: hinge }
joint j2 { type: fixed }
rule begin { lhs { s: s } rhs { a: a  t: t  a -> t: e } }
rule grow {
  lhs { t: t  p -> t as in }
  rhs { t: t  n: a  p -> n as in  n -> t: e }
}
rule stop { lhs { t: t  p -> t } rhs { p } }
rule make_a1: a => l1
rule make_a2: a => l2
rule make_j1: e => j1
rule make_j2: e => j2
"""

#: a shortcut that makes a finished l3 link in one step: costs 1, 2 and 3 mix
MIXED = (
    HEADER
    + """
rule quick {
  lhs { t: t  p -> t as in }
  rhs { t: t  n: l3  p -> n as in  n -> t: e }
}
"""
)


@pytest.mark.parametrize("n", range(0, 9))
def test_mixed_costs_equal_the_state_search(n: int) -> None:
    grammar = grammar_from(MIXED)
    assert dp(grammar, n).by_steps == count_designs(grammar, n).by_steps


def test_wasted_refinements_are_not_counted() -> None:
    # begin, make_a1, stop: the joint on a -> t is deleted with the tail, so refining it first
    # (5 derivations of 4 steps) gives no new design.
    assert dp(grammar_from(HEADER), 4).by_steps == {3: 2}


def test_a_shortcut_to_an_existing_design_is_caught_by_the_cross_check() -> None:
    # `quick` makes an l1 link that `grow` + `a1` make too: two derivation trees, one design
    ambiguous = MIXED.replace("n: l3", "n: l1")
    with pytest.raises(NotDecomposableError, match="ambiguous"):
        count_designs_dp(grammar_from(ambiguous), 8, verify_steps=6)


def test_interchangeable_siblings_are_refused() -> None:
    twins = (
        HEADER
        + """
rule legs { lhs { a: a } rhs { a: l1  x: leg  y: leg  a -> x  a -> y } }
rule end_leg { lhs { leg: leg  p -> leg } rhs { p  n: l1  p -> n: j1 } }
"""
    )
    with pytest.raises(NotDecomposableError, match="interchangeable"):
        dp(grammar_from(twins), 8)


def test_a_rule_matching_far_away_nodes_is_refused() -> None:
    far = HEADER + "rule far { lhs { a: a  b } rhs { a: l1  b } }\n"
    with pytest.raises(NotDecomposableError, match="not adjacent"):
        dp(grammar_from(far), 8)


def test_negative_budget_is_refused() -> None:
    from rgdsl.diag import ConfigError

    with pytest.raises(ConfigError):
        dp(shipped("standard"), -1)


@pytest.mark.slow
@pytest.mark.parametrize("name", SHIPPED)
@pytest.mark.parametrize("n", [8, 9, 10])
def test_shipped_counts_equal_the_state_search_slow(name: str, n: int) -> None:
    grammar = shipped(name)
    assert dp(grammar, n).by_steps == unbounded_state_search(grammar, n).by_steps


@pytest.mark.slow
@pytest.mark.parametrize("n", range(9, 12))
def test_mixed_costs_equal_the_state_search_slow(n: int) -> None:
    grammar = grammar_from(MIXED)
    assert dp(grammar, n).by_steps == unbounded_state_search(grammar, n).by_steps


@pytest.mark.parametrize(
    ("dot", "name"),
    [
        ("grammar_apr30", "standard"),
        ("grammar_apr24", "standard"),
        ("grammar_apr30_asym", "asymmetric"),
        ("grammar_apr30_wheel", "wheel"),
        ("grammar_jan21", "headtail"),
    ],
)
def test_original_grammars_count_like_their_shipped_ports(original_grammars, dot, name) -> None:
    # apr24 re-creates nodes instead of relabelling them in place: the same language
    from rgdsl.lang.dot import load_dot

    grammar = load_dot(original_grammars / f"{dot}.dot")
    result = count_designs_dp(grammar, 40, verify_steps=7)
    assert result.by_steps == dp(shipped(name), 40).by_steps
