"""Units per attribute have one source, the attribute schema (``rgdsl.lang.values``): the
compiler reads them from it, and the printer writes every quantity in its written unit."""

from __future__ import annotations

import pytest

from rgdsl.lang import compile_source
from rgdsl.lang.printer import grammar_to_rg
from rgdsl.lang.values import SI_UNITS, UNITS, WRITTEN_UNITS, units_of


@pytest.mark.parametrize("dimension", sorted(SI_UNITS))
def test_the_si_unit_of_a_dimension_converts_to_itself(dimension: str) -> None:
    unit_dimension, to_si = UNITS[SI_UNITS[dimension]]
    assert unit_dimension == dimension and to_si(0.37) == 0.37


def test_the_written_units_are_si_but_degrees_for_angles() -> None:
    assert WRITTEN_UNITS == {**SI_UNITS, "angle": "deg"}
    assert units_of("length") == ("m", "cm", "mm")


def test_every_quantity_is_printed_in_its_written_unit() -> None:
    source = (
        "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\nterminal edge joint\n"
        "link a { length: 15 cm, radius: 40 mm, density: 2500 g/m }\n"
        "joint j { type: hinge, torque: 2500 N*m }\n"
        "rule r { lhs { x: s } rhs { x: a  y: a  x -> y: j } }\n"
    )
    grammar, diags = compile_source(source)
    assert grammar is not None, [str(d) for d in diags]
    printed = grammar_to_rg(grammar)
    assert "length: 0.15 m" in printed and "radius: 0.04 m" in printed
    assert "density: 2.5 kg/m" in printed and "torque: 2500 N*m" in printed
    again, _ = compile_source(printed)
    assert again == grammar
