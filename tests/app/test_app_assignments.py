"""``FIELD=VALUE`` settings (``--set``, ``--option``) are read by one rule set
(``rgdsl.app.assignments``), in Python and on the command line alike."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.app.assignments import parse_assignments, typed_assignments
from rgdsl.control.config import MPPIConfig, apply_overrides
from rgdsl.diag import ConfigError
from rgdsl.search import Outcome
from rgdsl.store import Store


@dataclass(frozen=True)
class Settings:
    flag: bool = True
    count: int = 3
    limit: float | None = None


def test_a_value_may_hold_an_equals_sign_and_spaces_are_dropped() -> None:
    assert parse_assignments([" name = a=b "], "--set") == {"name": "a=b"}


def test_the_last_of_two_settings_of_one_key_wins() -> None:
    assert parse_assignments(["count=1", "count=2"], "--option") == {"count": "2"}


@pytest.mark.parametrize("option", ["--set", "--option"])
@pytest.mark.parametrize("item", ["count", "=3"])
def test_a_setting_without_key_or_equals_sign_is_refused_naming_the_option(
    option: str, item: str
) -> None:
    with pytest.raises(ConfigError, match=f"{option} '{item}' is not of the form FIELD=VALUE"):
        parse_assignments([item], option)


@pytest.mark.parametrize("text", ["False", "false", "no", "off", "0"])
def test_false_is_read_in_every_usual_spelling(text: str) -> None:
    assert typed_assignments([f"flag={text}"], Settings, "--option") == {"flag": False}


def test_an_optional_field_reads_none() -> None:
    assert typed_assignments(["limit=none"], Settings, "--option") == {"limit": None}


def test_an_unknown_key_is_refused_listing_the_settings() -> None:
    with pytest.raises(ConfigError, match="'colour' is not a setting here; settings: flag, count"):
        typed_assignments(["colour=red"], Settings, "--option")


def test_set_text_reaches_the_mppi_config_by_the_same_reader() -> None:
    config = apply_overrides(MPPIConfig(), parse_assignments([" horizon = 32 "], "--set"))
    assert config.horizon == 32


def test_option_flag_false_on_the_command_line_reaches_the_backend(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(
        "rgdsl.app.evaluator.SimEvaluator.__call__",
        lambda self, state, seed: Outcome(state.graph.number_of_nodes() / 10.0, ""),
    )
    store = tmp_path / "ghs.sqlite"
    args = ["search", "standard", "--algo", "ghs", "-n", "1", "--profile", "tiny",
            "--option", "prune_unfinishable=False", "--option", "num_samples=2",
            "--option", "opt_iter=1", "--store", str(store)]  # fmt: skip
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    with Store.open(store) as s:
        assert s.meta.search_config["prune_unfinishable"] is False
