"""Documented limits (docs/language.md, "Limits"): each is checked up front, at its place.

A value MuJoCo would refuse (an empty joint range, a zero torque, a link thinner than 1 mm) is
a located diagnostic of ``rgc check``, never a failure of the simulator later; a number too
long for Python's ``int()`` is a located error, never a traceback.
"""

from __future__ import annotations

import warnings

import pytest

from rgdsl.diag import Diagnostic
from rgdsl.lang import compile_source
from rgdsl.lang.dot import import_dot
from rgdsl.lang.lower import MAX_STEPS_LIMIT
from rgdsl.lang.values import MAX_MAGNITUDE, MIN_DENSITY, MIN_SIZE

HEADER = "rg 1\ngrammar g\nstart s\n{steps}node s\nterminal node link\nterminal edge joint\n"
RULE = "rule r {\n  lhs { s: s }\n  rhs { s: a  c: a  s -> c: j }\n}\n"


def grammar(link: str = "", joint: str = "", steps: str = "") -> str:
    return (
        HEADER.format(steps=f"max_steps {steps}\n" if steps else "")
        + f"link a {{ {link} }}\njoint j {{ {joint} }}\n"
        + RULE
    )


def errors(text: str) -> list[Diagnostic]:
    g, diags = compile_source(text, path="t.rg")
    errs = [d for d in diags if d.is_error]
    assert (g is None) == bool(errs)
    return errs


def the_error(text: str) -> Diagnostic:
    [err] = errors(text)
    return err


def column_of(text: str, needle: str) -> tuple[int, int]:
    for number, line in enumerate(text.split("\n"), start=1):
        if needle in line:
            return number, line.index(needle) + 1
    raise AssertionError(needle)


# max_steps -----------------------------------------------------------------------------------


def test_max_steps_at_the_limit_is_accepted() -> None:
    g, _ = compile_source(grammar(steps=str(MAX_STEPS_LIMIT)))
    assert g is not None and g.max_steps == MAX_STEPS_LIMIT


def test_max_steps_above_the_limit_is_rg127_at_the_number() -> None:
    text = grammar(steps=str(MAX_STEPS_LIMIT + 1))
    err = the_error(text)
    assert err.code == "RG127" and f"{MAX_STEPS_LIMIT}" in err.message
    assert (err.span.line, err.span.column) == column_of(text, str(MAX_STEPS_LIMIT + 1))


@pytest.mark.parametrize("digits", [4_000, 4_301, 100_000])
def test_a_max_steps_of_thousands_of_digits_is_rg127_not_a_traceback(digits: int) -> None:
    err = the_error(grammar(steps="9" * digits))
    assert err.code == "RG127"
    assert len(err.message) < 200  # the number is abbreviated, not repeated


def test_max_steps_zero_is_rg126() -> None:
    assert the_error(grammar(steps="0000")).code == "RG126"


# huge, infinite and NaN-like literals -----------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "code"),
    [
        ("1e400 m", "RG203"),  # overflows to inf
        ("9" * 5000 + " m", "RG203"),  # thousands of digits: inf, no int() limit
        ("0." + "0" * 5000 + "1 m", "RG214"),  # tiny, below 1 mm
        (f"{MAX_MAGNITUDE * 10:g} m", "RG214"),
    ],
)
def test_extreme_literals_are_located_errors(value: str, code: str) -> None:
    text = grammar(link=f"length: {value}")
    err = the_error(text)
    assert err.code == code and len(err.message) < 200
    assert (err.span.line, err.span.column) == column_of(text, value[:10])


# values MuJoCo refuses -------------------------------------------------------------------------


@pytest.mark.parametrize("limits", ["[0 deg, 0 deg]", "[10 deg, 10 deg]", "[30 deg, -30 deg]"])
def test_an_empty_or_inverted_joint_range_is_rg216_at_the_value(limits: str) -> None:
    text = grammar(joint=f"limits: {limits}")
    err = the_error(text)
    assert err.code == "RG216"
    assert (err.span.line, err.span.column) == column_of(text, limits)
    assert err.span.end_column - err.span.column == len(limits)


@pytest.mark.parametrize(
    ("attr", "kind"),
    [
        ("length: 0 m", "link"),
        ("length: 0.5 mm", "link"),
        ("radius: 0 m", "link"),
        ("density: 0 kg/m", "link"),
        ("density: 0.5 g/m", "link"),
        ("friction: -1", "link"),
        ("torque: 0 N*m", "joint"),
        ("kd: -0.5", "joint"),
        ("kp: -1", "joint"),
        ("axis: [0, 0, 0]", "joint"),
        ("axis: [1e-9, 0, 0]", "joint"),
        ("rotation: 90 deg about [1e-9, 0, 0]", "joint"),
        ("offset: 2e6", "joint"),
    ],
)
def test_values_mujoco_refuses_are_rg214(attr: str, kind: str) -> None:
    text = grammar(**{kind: attr})
    assert [e.code for e in errors(text)] == ["RG214"]


def test_the_smallest_accepted_values_make_a_model_mujoco_compiles() -> None:
    """The boundaries are real: MuJoCo accepts what rgc check accepts at its edges."""
    from rgdsl.derive import derive, replay_indices
    from rgdsl.mjcf import compile_model
    from rgdsl.robot.build import build_robot

    text = grammar(
        link=f"length: {MIN_SIZE} m, radius: {MIN_SIZE} m, density: {MIN_DENSITY} kg/m",
        joint="torque: 1e-6 N*m, axis: [1e-6, 0, 0], limits: [0 deg, 1e-6 deg], kp: 0, kd: 0",
    )
    g, diags = compile_source(text)
    assert g is not None, diags
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = compile_model(build_robot(derive(g, replay_indices(g, [0]).steps)), validate=False)
    assert model.njnt == 2  # the free root and the hinge


# the DOT importer keeps the same ranges --------------------------------------------------------

DOT = (
    'digraph r {{ subgraph L {{ a [require_label="s"] }} subgraph R {{ a [label="s"] '
    "b [shape=capsule] a -> b [type=hinge, {attr}] }} }}"
)


@pytest.mark.parametrize("attr", ['limits="10 10"', 'limits="5 -5"', "torque=0", "kd=-1"])
def test_dot_values_outside_the_rg_ranges_are_rg160(attr: str) -> None:
    g, diags = import_dot(DOT.format(attr=attr), path="x.dot")
    assert g is None and [d.code for d in diags if d.is_error] == ["RG160"]


def test_dot_limits_zero_zero_still_mean_unlimited() -> None:
    g, _ = import_dot(DOT.format(attr='limits="0 0"'), path="x.dot")
    assert g is not None and g.rules[0].rhs_edges[0].label.joint.limits is None
