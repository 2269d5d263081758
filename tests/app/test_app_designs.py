"""The design a command line names (``rgdsl.app.designs``): ``rgc derive`` and ``rgc eval``
read a derivation by the same rules."""

from __future__ import annotations

from pathlib import Path

import pytest

from rgdsl.app.designs import build_derivation, design_arg, parse_indices, parse_rules
from rgdsl.derive import Step, replay
from rgdsl.derive.designfile import save_design
from rgdsl.derive.hashing import canonical_hash
from rgdsl.diag import ConfigError, DesignFileError
from rgdsl.lang import load_grammar

FROZEN_LAKE = "0,1,1,1,6,7,10,11,13,2,4,3,4,16,8,14,4,8,3,15,15,5,3,9,8"


def test_a_rule_may_name_its_match() -> None:
    assert parse_rules("make_robot, append_body@2") == [
        Step("make_robot", 0),
        Step("append_body", 2),
    ]


def test_a_match_that_is_no_number_is_refused_with_an_example() -> None:
    with pytest.raises(ConfigError, match="NAME or NAME@MATCH"):
        parse_rules("append_body@two")


def test_indices_must_be_numbers() -> None:
    with pytest.raises(ConfigError, match="not a comma-separated list of rule indices"):
        parse_indices("0,one")


def test_exactly_one_way_of_choosing_steps() -> None:
    with pytest.raises(ConfigError, match="exactly one of --rules, --indices or --random"):
        build_derivation(load_grammar("standard"), rules="make_robot", indices="0")


def test_a_grammar_and_its_indices_name_the_design_derive_writes(tmp_path: Path) -> None:
    grammar = load_grammar("standard")
    derivation = build_derivation(grammar, indices=FROZEN_LAKE)
    path = tmp_path / "lake.json"
    save_design(path, grammar, derivation)
    from_grammar = design_arg("standard", indices=FROZEN_LAKE)
    assert from_grammar.label == f"standard --indices {FROZEN_LAKE}"
    expected = canonical_hash(replay(grammar, derivation))
    assert canonical_hash(from_grammar.graph) == expected
    assert canonical_hash(design_arg(str(path)).graph) == expected


def test_a_design_file_takes_no_derivation(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="apply to a grammar, not to a design file"):
        design_arg(str(tmp_path / "lake.json"), rules="make_robot")


def test_a_derivation_that_leaves_nonterminals_names_no_robot() -> None:
    with pytest.raises(DesignFileError, match="leaves nonterminals"):
        design_arg("standard", indices="0,1")
