"""Executor plug-ins: where evaluations run does not change what a search finds."""

from __future__ import annotations

import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.diag import PluginError
from rgdsl.search import get_backend, run_search
from rgdsl.search.executors import (
    ProcessPool,
    SerialExecutor,
    available_executors,
    get_executor,
)
from rgdsl.search.toy import toy_reward


def _random(space):
    cls = get_backend("random")
    return cls(space, cls.config_from_dict({"max_tries": 50}), seed=0)


def _rows(store) -> list[tuple]:
    return [(r.eval_index, r.rule_indices, r.reward, r.eval_seed) for r in store.iter_evaluations()]


def test_process_and_ray_are_registered() -> None:
    assert {"process", "ray"} <= set(available_executors())


def test_one_process_job_runs_in_the_calling_process() -> None:
    with get_executor("process")(1) as pool:
        assert isinstance(pool, SerialExecutor)
    with get_executor("process")(2) as pool:
        assert isinstance(pool, ProcessPool)


def test_an_unknown_executor_is_refused_with_the_installed_ones() -> None:
    with pytest.raises(PluginError, match="process"):
        get_executor("slurm")


def test_rgc_search_with_an_unknown_executor_exits_with_a_message(tmp_path) -> None:
    result = CliRunner().invoke(
        main,
        ["search", "standard", "-n", "1", "--executor", "slurm", "--store", str(tmp_path / "s")],
    )
    assert result.exit_code != 0
    assert "'slurm' is not an installed executor" in result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "s").exists()


def test_a_ray_search_finds_what_a_serial_one_finds(space, new_store, on_ray_cluster) -> None:
    serial = new_store(_random(space), batch=2, name="serial.sqlite")
    run_search(
        _random(space),
        space,
        toy_reward,
        serial,
        iterations=4,
        seed=0,
        workers=2,
        executor=SerialExecutor(),
    )
    on_ray = new_store(_random(space), batch=2, name="ray.sqlite")
    pool = get_executor("ray")(2)
    try:
        run_search(
            _random(space),
            space,
            toy_reward,
            on_ray,
            iterations=4,
            seed=0,
            workers=2,
            executor=pool,
        )
    finally:
        pool.shutdown()
    assert _rows(on_ray) == _rows(serial) and len(_rows(serial)) >= 4
    assert {r.worker for r in on_ray.iter_evaluations()} != {
        r.worker for r in serial.iter_evaluations()
    }
