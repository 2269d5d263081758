"""Nonsense option values are refused before any work, with a message naming the option.

Ranges of shared options (seeds, step counts, depths) are click's usage errors (exit 2); a
backend's ``--option`` values are checked against the bounds its Config declares (exit 1).
Both ``--set`` and ``--option`` read text the same way (:mod:`rgdsl.settings`).
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from cli_helpers import rgc

from rgdsl.app.assignments import typed_assignments
from rgdsl.diag import ConfigError
from rgdsl.search.mcts import MCTSConfig
from rgdsl.search.random_search import RandomSearchConfig
from rgdsl.settings import parse_value


@pytest.fixture(autouse=True)
def nothing_simulates(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("an evaluation ran although an option is nonsense")

    monkeypatch.setattr("rgdsl.exec.evaluate", refuse)
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", refuse)


def _usage_error(result: object, option: str) -> None:
    text = result.output  # type: ignore[attr-defined]
    assert result.exit_code == 2, text  # type: ignore[attr-defined]
    assert f"Invalid value for '{option}'" in text and "Traceback" not in text, text


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["derive", "standard", "--random", "--seed", "-5"], "--seed"),
        (["derive", "standard", "--random", "--max-steps", "-1"], "--max-steps"),
        (["derive", "standard", "--random", "--max-steps", "0"], "--max-steps"),
        (["count", "standard", "--max-steps", "-3"], "--max-steps"),
        (["count", "standard", "--max-steps", "5", "--max-states", "0"], "--max-states"),
        (["eval", "design.json", "--seed", "-1"], "--seed"),
        (["eval", "design.json", "-j", "0"], "-j"),
        (["search", "standard", "-n", "0"], "-n"),
        (["search", "standard", "-n", "-4"], "-n"),
        (["search", "standard", "-n", "1", "-j", "0"], "-j"),
        (["search", "standard", "-n", "1", "-j", "100000"], "-j"),
        (["eval", "design.json", "-j", "100000"], "-j"),
        (["search", "standard", "-n", "1", "--depth", "100000000"], "--depth"),
        (["search", "standard", "-n", "1", "--seed", "-2"], "--seed"),
    ],
    ids=lambda x: " ".join(x) if isinstance(x, list) else x,
)
def test_out_of_range_values_are_usage_errors(argv: list[str], option: str) -> None:
    _usage_error(rgc(*argv), option)


def test_a_backend_setting_below_its_bound_is_refused_before_the_search(tmp_path: Path) -> None:
    store = tmp_path / "run.sqlite"
    result = rgc(
        "search", "standard", "--algo", "random", "-n", "1", "--option", "max_tries=-5",
        "--store", str(store),
    )  # fmt: skip
    assert result.exit_code == 1
    assert "random search setting 'max_tries' must be at least 1, got -5" in result.output
    assert not store.exists()


def test_a_huge_number_is_a_clear_error_not_a_traceback() -> None:
    with pytest.raises(ConfigError, match="'max_tries' must be an integer"):
        typed_assignments(("max_tries=" + "9" * 5000,), MCTSConfig, "--option")


def test_bounds_hold_however_the_config_is_built() -> None:
    with pytest.raises(ConfigError, match="'max_tries' must be at least 1, got 0"):
        RandomSearchConfig(max_tries=0)


def test_a_nan_setting_is_refused() -> None:
    with pytest.raises(ConfigError, match="'amaf_threshold' must be at least 0, got nan"):
        MCTSConfig(amaf_threshold=math.nan)


def test_an_open_bound_refuses_its_end() -> None:
    from rgdsl.search.ghs import ghs

    with pytest.raises(ConfigError, match="'lr' must be greater than 0"):
        ghs.GHSConfig(lr=0.0)


@pytest.mark.parametrize("text", ["False", "false", "no", "off", "0"])
def test_a_boolean_option_reads_the_usual_spellings_of_false(text: str) -> None:
    from rgdsl.search.ghs import ghs

    values = typed_assignments((f"prune_unfinishable={text}",), ghs.GHSConfig, "--option")
    assert values == {"prune_unfinishable": False}


def test_set_and_option_read_text_with_one_reader() -> None:
    """``--set``'s parser is the shared one, so booleans and numbers read alike in both."""
    from rgdsl.control.config import _parse_text

    assert _parse_text("samples", "32", int) == parse_value("32", int, name="x", what="x")
    assert _parse_text("flag", "False", bool) is False
    with pytest.raises(ConfigError, match="MPPI config field 'flag' must be true or false"):
        _parse_text("flag", "maybe", bool)


def test_every_command_with_actuator_offers_every_actuator_model() -> None:
    from rgdsl.cli.options import actuator_option

    from rgdsl.mjcf.actuators import ACTUATOR_MODELS

    @actuator_option
    def probe(actuator: str) -> None: ...

    (param,) = probe.__click_params__
    assert tuple(param.type.choices) == ACTUATOR_MODELS


@pytest.mark.parametrize("command", ["derive", "eval", "search", "pareto"])
def test_seed_options_share_one_range(command: str) -> None:
    result = rgc(command, "--seed", "-1", "x")
    assert result.exit_code == 2
    assert "--seed" in result.output
