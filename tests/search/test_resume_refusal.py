"""A resume with other settings names the settings that differ, not two cut-off JSON dumps."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.search import Outcome
from rgdsl.store import SearchMeta


def _stub_reward(self, state, seed: int) -> Outcome:
    return Outcome(float(state.graph.number_of_nodes()) / 10.0, "")


def _meta(evaluator_config: dict) -> SearchMeta:
    return SearchMeta(
        grammar_name="g",
        grammar_hash="h",
        grammar_text="",
        terrain="flat",
        evaluator_config=evaluator_config,
        search_config={},
        backend="random",
        seed=0,
    )


def test_a_differing_config_key_is_named_with_both_values() -> None:
    long_tail = {f"k{i}": i for i in range(40)}  # dumps far beyond the 120-character cut
    store = _meta({"profile": "quick", "mppi": {"horizon": 16, **long_tail}})
    run = _meta({"profile": "paper", "mppi": {"horizon": 32, **long_tail}})
    assert store.mismatches(run) == [
        "evaluator_config.mppi.horizon: store has 16, this run has 32",
        'evaluator_config.profile: store has "quick", this run has "paper"',
    ]


def test_a_key_only_one_side_has_is_named() -> None:
    lines = _meta({"a": 1}).mismatches(_meta({"a": 1, "b": 2}))
    assert lines == ["evaluator_config.b: the store has none, this run has 2"]


def test_resuming_with_another_profile_names_the_profile(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _stub_reward)
    store = str(tmp_path / "run.sqlite")
    args = ["search", "standard", "--algo", "random", "-n", "1", "--store", store]
    assert CliRunner().invoke(main, args).exit_code == 0
    result = CliRunner().invoke(main, [*args, "--profile", "quick"])
    assert result.exit_code == 1
    assert 'evaluator_config.profile: store has "paper", this run has "quick"' in result.output
    assert "..." not in result.output


SPELLED_OUT = {  # the contact record of stores made while it listed MuJoCo's defaults too
    "cone": "pyramidal",
    "impratio": 1.0,
    "noslip_iterations": 0,
    "solimp": [0.9, 0.95, 0.001, 0.5, 2.0],
    "solref": [0.02, 1.0],
}


def _respell_contact(store: str, contact: dict) -> None:
    """Rewrite the store's recorded contact model, as an older rgdsl would have written it."""
    import json
    import sqlite3

    with sqlite3.connect(store) as conn:
        (text,) = conn.execute("SELECT value FROM meta WHERE key = 'evaluator_config'").fetchone()
        config = json.loads(text)
        for identity in [p["identity"] for p in config.get("terrains", [])] or [config]:
            identity["contact"] = contact
        conn.execute(
            "UPDATE meta SET value = ? WHERE key = 'evaluator_config'",
            (json.dumps(config, sort_keys=True),),
        )


def _evaluations(store: str) -> int:
    from rgdsl.store import Store

    with Store.open(store) as s:
        return len(list(s.iter_evaluations()))


@pytest.mark.parametrize("terrain", ["flat", "flat,ridged"])
def test_a_store_that_spells_out_the_default_contact_softness_resumes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, terrain: str
) -> None:
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _stub_reward)
    store = str(tmp_path / "run.sqlite")
    args = ["search", "standard", "--algo", "random", "--store", store, "--terrain", terrain]
    assert CliRunner().invoke(main, [*args, "-n", "2"]).exit_code == 0
    _respell_contact(store, SPELLED_OUT)
    result = CliRunner().invoke(main, [*args, "-n", "4"])
    assert result.exit_code == 0, result.output
    assert _evaluations(store) == 4


def test_a_store_of_another_contact_model_is_still_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _stub_reward)
    store = str(tmp_path / "run.sqlite")
    args = ["search", "standard", "--algo", "random", "--store", store]
    assert CliRunner().invoke(main, [*args, "-n", "2"]).exit_code == 0
    _respell_contact(store, {**SPELLED_OUT, "cone": "elliptic"})
    result = CliRunner().invoke(main, [*args, "-n", "4"])
    assert result.exit_code == 1
    assert 'evaluator_config.contact.cone: store has "elliptic"' in result.output
    assert _evaluations(store) == 2
