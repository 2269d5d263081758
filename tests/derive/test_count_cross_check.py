"""``rgc count``: the cross-check says what it compared, and a stopped count names its flag."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner
from rgdsl.cli.main import main

#: a chain grammar whose only design needs 9 steps (s -> a1 -> ... -> a8 -> link)
CHAIN = (
    "rg 1\ngrammar chain\nstart s\nnode s, "
    + ", ".join(f"a{i}" for i in range(1, 9))
    + "\nterminal node link\nrule r0: s => a1\n"
    + "".join(f"rule r{i}: a{i} => a{i + 1}\n" for i in range(1, 8))
    + "rule r8: a8 => link\n"
)


def _count(*args: str):
    return CliRunner().invoke(main, ["count", *args])


def test_a_cross_check_shorter_than_the_shortest_design_says_it_compared_nothing(
    tmp_path: Path,
) -> None:
    grammar = tmp_path / "chain.rg"
    grammar.write_text(CHAIN)
    result = _count(str(grammar), "--max-steps", "12")
    assert result.exit_code == 0, result.output
    assert result.output.startswith("1 distinct complete designs")
    assert (
        "the cross-check against the state search (up to 7 steps) compared nothing: the "
        "shortest design needs 9 steps (pass --verify-steps 9 to check it)" in result.output
    )


def test_a_cross_check_that_reaches_designs_says_how_many_it_compared(tmp_path: Path) -> None:
    grammar = tmp_path / "chain.rg"
    grammar.write_text(CHAIN)
    result = _count(str(grammar), "--max-steps", "12", "--verify-steps", "9")
    assert "cross-checked against the state search up to 9 steps (1 design)" in result.output


def test_a_state_search_over_its_budget_names_the_flag() -> None:
    result = _count("standard", "--method", "states", "--max-steps", "12", "--max-states", "5")
    assert result.exit_code == 1
    assert "raise --max-states" in result.output and "Traceback" not in result.output
