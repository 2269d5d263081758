"""``--contact`` picks the contact model of an evaluation, an export and a search."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_helpers import rgc

from rgdsl.mjcf import CONTACT_MODELS, ContactConfig


def test_eval_records_the_contact_model_it_simulated_with(
    inputs: dict[str, Path], tmp_path: Path
) -> None:
    out = tmp_path / "result.json"
    args = ["eval", str(inputs["design"]), "--profile", "tiny", "--threads", "1"]
    result = rgc(*args, "--contact", "elliptic", "-o", str(out))
    assert result.exit_code == 0, result.output
    recorded = json.loads(out.read_text())["contact"]
    assert ContactConfig.of(recorded) == CONTACT_MODELS["elliptic"]


def test_export_writes_the_chosen_contact_model(inputs: dict[str, Path]) -> None:
    result = rgc("export", str(inputs["design"]), "--contact", "elliptic")
    assert result.exit_code == 0, result.output
    assert 'cone="elliptic"' in result.output and 'noslip_iterations="10"' in result.output


def test_an_unknown_contact_model_is_a_usage_error_listing_the_models(
    inputs: dict[str, Path],
) -> None:
    result = rgc("eval", str(inputs["design"]), "--contact", "icy")
    assert result.exit_code == 2
    assert all(name in result.output for name in CONTACT_MODELS)


def test_a_search_records_its_contact_model_and_refuses_another_on_resume(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from rgdsl.search import Outcome
    from rgdsl.store import Store

    monkeypatch.setattr(
        "rgdsl.app.evaluator.SimEvaluator.__call__",
        lambda self, state, seed: Outcome(float(len(state.graph)), ""),
    )
    store = str(tmp_path / "run.sqlite")
    args = ["search", "standard", "--algo", "random", "--store", store]
    assert rgc(*args, "-n", "1", "--contact", "hard").exit_code == 0
    with Store.open(store) as s:
        recorded = s.meta.evaluator_config["contact"]
    assert ContactConfig.of(recorded) == CONTACT_MODELS["hard"]
    again = rgc(*args, "-n", "2")  # the default contact model: another evaluator
    assert again.exit_code == 1
    assert "evaluator_config.contact" in again.output
