"""``rgc count``: generating polynomials by default, the state search as fallback and check."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner
from derive_fixtures import compiled_standard
from rgdsl.cli.main import main
from toy_grammars import TWINS


@pytest.fixture(autouse=True)
def _needs_compiler() -> None:
    compiled_standard()  # skips while `rgdsl.lang.load_grammar` does not exist


def run(*args: str):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def test_forty_steps_of_standard_are_counted_exactly() -> None:
    result = run("count", "standard", "--max-steps", "40", "--verify-steps", "4")
    assert result.exit_code == 0, result.output
    assert result.output.startswith("300239975158033 distinct complete designs")
    assert "cross-checked against the state search up to 4 steps" in result.output


def test_both_methods_print_the_same_minimal_steps() -> None:
    dp = run("count", "wheel", "--max-steps", "7")
    states = run("count", "wheel", "--max-steps", "7", "--method", "states")
    line = "by minimal steps: 4: 1, 7: 28"
    assert line in dp.output and line in states.output
    assert "distinct states explored" in states.output


def test_enumerate_cross_checks_every_method() -> None:
    result = run("count", "standard", "--max-steps", "5", "--enumerate")
    assert result.exit_code == 0, result.output
    assert "hole types" in result.output and "cross-check: OK" in result.output


def test_a_grammar_outside_the_class_falls_back_with_a_note(tmp_path: Path) -> None:
    path = tmp_path / "twins.rg"
    path.write_text(TWINS)
    result = CliRunner().invoke(main, ["count", str(path), "--max-steps", "3"])
    assert result.exit_code == 0, result.output
    assert "interchangeable" in result.output and "state search instead" in result.output
    # {l1, l1}, {l1, l2}, {l2, l2}: the unordered pairs, not 4 ordered ones
    assert "3 distinct complete designs" in result.output


def test_first_match_with_dp_is_a_clear_error() -> None:
    result = CliRunner().invoke(
        main, ["count", "standard", "--max-steps", "5", "--first-match", "--method", "dp"]
    )
    assert result.exit_code == 1
    assert "--first-match needs --method states" in result.output
