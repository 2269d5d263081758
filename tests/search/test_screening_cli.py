"""rgc search --screen/--stop-after, and what rgc results and rgc best say of a screened store."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.store import Store


def _run(*args: str):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--profile", "quick", "--screen", "paper"), "costs as much as the final"),
        (("--profile", "quick", "--screen-floor", "4.1"), "--screen-floor sets the bar"),
        (("--profile", "quick", "--stop-after", "48"), "1 <= K < 48"),
        (("--profile", "paper", "--screen", "quick", "--screen-margin", "-1"), "below 0"),
        (("--terrain", "flat,ridged", "--screen", "quick"), "works on one terrain"),
    ],
)
def test_screening_that_makes_no_sense_is_refused_before_a_store_exists(
    tmp_path: Path, args: tuple[str, ...], message: str
) -> None:
    store = tmp_path / "s.sqlite"
    result = _run("search", "standard", "--algo", "random", "-n", "1", "--store", str(store), *args)
    assert result.exit_code == 1, result.output
    assert message in result.output and "Traceback" not in result.output
    assert not store.exists()


def _screened_search(tmp_path: Path, floor: str) -> Path:
    store = tmp_path / "s.sqlite"
    result = _run(
        "search", "standard", "--algo", "random", "-n", "3", "--profile", "tiny",
        "--stop-after", "1", "--screen-floor", floor, "--store", str(store),
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    return store


def test_a_search_whose_every_design_is_screened_out_has_no_best(tmp_path: Path) -> None:
    store = _screened_search(tmp_path, "9.9")
    best = _run("best", str(store))
    assert best.exit_code == 0 and "no valid design yet" in best.output
    assert "screened out" in best.output


def test_rgc_results_counts_the_designs_screened_out(tmp_path: Path) -> None:
    store = _screened_search(tmp_path, "9.9")
    with Store.open(store) as s:
        out = sum(r.screened_out for r in s.iter_evaluations())
    assert out >= 3
    summary = _run("results", str(store))
    assert f"{out} screened out ({out} stopped early)" in summary.output


def test_rgc_best_ranks_the_full_fidelity_results_of_a_screened_search(tmp_path: Path) -> None:
    store = _screened_search(tmp_path, "-50")
    with Store.open(store) as s:
        full = [r for r in s.iter_evaluations() if r.fidelity == "full" and r.valid]
    assert full
    best = _run("best", str(store))
    assert best.exit_code == 0 and f"{max(r.reward for r in full):.4f}" in best.output
