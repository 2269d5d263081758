"""The search job of the application layer (``rgdsl.app.search_job``): what it builds, which
stored results it reuses, and how many cores it takes."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from rgdsl.app.search_job import (
    SearchRequest,
    backend_settings,
    prepare_search,
    threads_per_evaluation,
)
from rgdsl.diag import ConfigError
from rgdsl.search import Outcome
from rgdsl.search.ghs.ghs import GHSConfig
from rgdsl.search.random_search import RandomSearchConfig


def _links_reward(self: object, state: object, seed: int) -> Outcome:
    """A stand-in for MuJoCo: more links is better."""
    return Outcome(state.graph.number_of_nodes() / 10.0, "")  # type: ignore[attr-defined]


@pytest.fixture
def no_mujoco(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _links_reward)


def _request(store: Path, **changes: object) -> SearchRequest:
    values: dict[str, object] = {
        "grammar": "standard",
        "iterations": 2,
        "backend": "random",
        "profile": "tiny",
        "store_path": store,
        "threads": 1,
    }
    return SearchRequest(**{**values, **changes})  # type: ignore[arg-type]


def test_preparing_a_search_simulates_nothing_and_creates_no_store(tmp_path: Path) -> None:
    store = tmp_path / "run.sqlite"
    job = prepare_search(_request(store))
    assert job.meta.backend == "random" and job.meta.grammar_name == "standard"
    assert job.meta.search_config["max_depth"] == 40
    assert not store.exists()


def test_a_job_stores_its_evaluations_and_the_same_job_resumes(
    tmp_path: Path, no_mujoco: None
) -> None:
    store = tmp_path / "run.sqlite"
    opened: list[bool] = []
    first = prepare_search(_request(store)).run(on_open=opened.append)
    again = prepare_search(_request(store, iterations=3)).run(on_open=opened.append)
    assert opened == [False, True]
    assert (first.resumed, again.resumed) == (False, True)
    assert first.summary.iterations_done == 2 and again.summary.iterations_done == 3
    assert again.summary.evaluations >= 3 and again.summary.simulated < again.summary.evaluations


def test_an_async_search_records_its_schedule_in_the_identity(tmp_path: Path) -> None:
    job = prepare_search(_request(tmp_path / "s.sqlite", asynchronous=True))
    assert job.meta.search_config["schedule"] == "async"


def test_ghs_schedule_spans_the_requested_iterations() -> None:
    assert backend_settings(GHSConfig, {}, 150, None) == {"num_iterations": 150}


def test_an_explicit_backend_settings_wins_over_the_iterations() -> None:
    values = {"num_iterations": 40}
    assert backend_settings(GHSConfig, values, 150, None) == values


def test_a_backend_without_a_schedule_is_left_alone() -> None:
    assert backend_settings(RandomSearchConfig, {}, 150, None) == {}


def test_a_resumed_ghs_store_keeps_the_backend_settings_it_started_with(
    tmp_path: Path, no_mujoco: None
) -> None:
    store = tmp_path / "ghs.sqlite"
    cheap = {"num_samples": 2, "opt_iter": 1}
    prepare_search(_request(store, backend="ghs", iterations=1, options=cheap)).run()
    assert backend_settings(GHSConfig, {}, 10, store)["num_iterations"] == 1


def test_a_resumed_ghs_store_keeps_the_numerics_it_started_with(
    tmp_path: Path, no_mujoco: None
) -> None:
    """A store started in float64 (the default before float32) resumes in float64 when the
    run leaves dtype unset, and continues the same search."""
    store = tmp_path / "ghs.sqlite"
    cheap = {"num_samples": 2, "opt_iter": 1}
    first = prepare_search(
        _request(store, backend="ghs", iterations=1, options={**cheap, "dtype": "float64"})
    ).run()
    assert backend_settings(GHSConfig, {}, 10, store) == {"num_iterations": 1, "dtype": "float64"}
    again = prepare_search(_request(store, backend="ghs", iterations=2, options=cheap)).run()
    assert (first.summary.iterations_done, again.resumed, again.summary.iterations_done) == (
        1,
        True,
        2,
    )


def test_a_new_ghs_search_leaves_its_numerics_to_the_config_default() -> None:
    assert "dtype" not in backend_settings(GHSConfig, {}, 10, None)


def test_threads_default_to_this_machines_cores_shared_by_the_jobs() -> None:
    cores = len(os.sched_getaffinity(0))
    assert threads_per_evaluation("process", 1, None) == cores


def test_more_threads_than_cores_is_refused_with_the_fix() -> None:
    cores = len(os.sched_getaffinity(0))
    with pytest.raises(ConfigError, match=rf"need {2 * cores} cores; this machine has {cores}"):
        threads_per_evaluation("process", 2, cores)


def test_a_ray_task_asks_for_one_thread_unless_told() -> None:
    assert threads_per_evaluation("ray", 64, None) == 1
