"""Searches on a real two-node Ray cluster (the session's ``ray_cluster`` fixture)."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from faulty import FaultyEvaluator, attempt_pids, attempts, grammar_and_package_file
from test_faults import HERE, SECOND, _alive, _wait_for

from rgdsl.search import get_backend, run_search
from rgdsl.search.base import eval_seed
from rgdsl.search.executors import SerialExecutor, get_executor
from rgdsl.search.toy import toy_reward
from rgdsl.store import Store


def test_shipped_grammars_are_found_beside_a_folder_named_rgdsl(tmp_path: Path) -> None:
    (tmp_path / "rgdsl").mkdir()  # empty: `import rgdsl` finds a namespace package here first
    code = (
        "import sys; sys.path.insert(0, '')\n"
        "import rgdsl; assert rgdsl.__file__ is None\n"
        "from rgdsl.lang import load_grammar\n"
        "print(load_grammar('standard').name)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "standard"


def test_ray_workers_find_shipped_grammars_from_a_folder_holding_rgdsl(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, on_ray_cluster
) -> None:
    from rgdsl.lang import load_grammar

    (tmp_path / "rgdsl").mkdir()
    monkeypatch.chdir(tmp_path)  # Ray puts the driver's working directory first on sys.path
    pool = get_executor("ray")(2)
    try:
        seen = [pool.submit(grammar_and_package_file, "standard") for _ in range(2)]
        assert [f.result(timeout=120) for f in seen] == [(load_grammar("standard").name, None)] * 2
    finally:
        pool.shutdown()


# -- faults on the cluster (the node-loss test comes last: it restarts the worker node) -----


def _random(space):
    cls = get_backend("random")
    return cls(space, cls.config_from_dict({"max_tries": 50}), seed=0)


def _rows(store) -> list[tuple]:
    return [(r.eval_index, r.rule_indices, r.reward) for r in store.iter_evaluations()]


def _search(space, store, evaluate, executor, *, iterations=4) -> None:
    run_search(
        _random(space),
        space,
        evaluate,
        store,
        iterations=iterations,
        seed=0,
        workers=2,
        executor=executor,
    )


def _serial(space, new_store, iterations=4) -> list[tuple]:
    store = new_store(_random(space), batch=2, name="serial.sqlite")
    _search(space, store, toy_reward, SerialExecutor(), iterations=iterations)
    return _rows(store)


def _log(tmp_path: Path) -> Path:
    log = tmp_path / "log"
    log.mkdir()
    return log


def test_a_ray_worker_that_dies_is_replaced_and_its_task_run_again(
    space, new_store, tmp_path, on_ray_cluster
) -> None:
    log = _log(tmp_path)
    evaluate = FaultyEvaluator(str(log), frozenset({SECOND}), how="sigkill", crashes=1)
    store = new_store(_random(space), batch=2)
    pool = get_executor("ray")(2)
    try:
        _search(space, store, evaluate, pool)
    finally:
        pool.shutdown()
    assert _rows(store) == _serial(space, new_store)
    tries = attempts(log)
    assert tries.pop(SECOND) == 2
    assert set(tries.values()) == {1}


def test_a_killed_ray_driver_resumes_without_repeating_what_finished(
    space, new_store, tmp_path, on_ray_cluster
) -> None:
    log = _log(tmp_path)
    gated = [eval_seed(0, k) for k in range(2, 40)]
    config = tmp_path / "drive.json"
    store = tmp_path / "driven.sqlite"
    config.write_text(
        json.dumps(
            {
                "store": str(store),
                "log": str(log),
                "iterations": 6,
                "jobs": 2,
                "executor": "ray",
                "gate_seeds": gated,
            }
        )
    )

    def drive() -> subprocess.Popen:
        return subprocess.Popen(
            [sys.executable, str(HERE / "drive.py"), str(config)],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env=on_ray_cluster.env(),
        )

    proc = drive()
    try:
        _wait_for(lambda: len(attempts(log)) == 4, "evaluations 2 and 3 to start", 120)
    finally:
        proc.kill()
    proc.wait()
    with Store.open(store) as s:
        assert s.count_evaluations() == 2
    workers = attempt_pids(log)
    _wait_for(lambda: not any(_alive(pid) for pid in workers), "Ray to end the tasks", 60)

    (log / "open").touch()
    proc = drive()
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 0, out
    tries = attempts(log)
    assert tries[eval_seed(0, 0)] == tries[eval_seed(0, 1)] == 1
    assert tries[eval_seed(0, 2)] == tries[eval_seed(0, 3)] == 2
    with Store.open(store) as s:
        assert _rows(s) == _serial(space, new_store, iterations=6)


def test_a_lost_node_s_tasks_run_again_and_the_search_ends_as_a_serial_one(
    space, new_store, tmp_path, on_ray_cluster
) -> None:
    log = _log(tmp_path)
    gated = frozenset(eval_seed(0, k) for k in range(2, 4))
    evaluate = FaultyEvaluator(str(log), gate_seeds=gated)
    store = new_store(_random(space), batch=2)
    pool = get_executor("ray")(2)
    lost: list[BaseException | None] = []

    def lose_the_worker_node() -> None:
        try:
            # one CPU per node: evaluations 2 and 3 run one on each node, held at their gate
            _wait_for(lambda: sum(attempts(log).get(s, 0) for s in gated) == 2, "2 and 3", 120)
            on_ray_cluster.kill_worker()
            lost.append(None)
        except BaseException as err:  # reported below
            lost.append(err)
        finally:
            (log / "open").touch()

    killer = threading.Thread(target=lose_the_worker_node)
    killer.start()
    try:
        _search(space, store, evaluate, pool, iterations=6)  # the store is this thread's
    finally:
        (log / "open").touch()
        killer.join()
        pool.shutdown()
        on_ray_cluster.start_worker()
    assert lost == [None]
    assert max(attempts(log)[s] for s in gated) == 2  # the lost node's evaluation, again
    assert _rows(store) == _serial(space, new_store, iterations=6)


def test_rgc_search_runs_real_evaluations_on_the_cluster(tmp_path: Path, on_ray_cluster) -> None:
    """End to end: the command line, MuJoCo and MPPI (tiny profile) on both nodes, from a
    working directory holding a folder named rgdsl."""
    (tmp_path / "rgdsl").mkdir()
    store = tmp_path / "run.sqlite"
    rgc = str(Path(sys.executable).with_name("rgc"))
    args = ["search", "standard", "--algo", "random", "-n", "2", "-j", "2", "--profile", "tiny"]
    args += ["--executor", "ray", "--eval-timeout", "600", "--store", str(store)]
    out = subprocess.run(
        [rgc, *args],
        cwd=tmp_path,
        env=on_ray_cluster.env(),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    with Store.open(store) as s:
        rows = list(s.iter_evaluations())
    assert len(rows) >= 2 and any(r.reward is not None for r in rows)
    assert not any(r.reason.startswith(("worker died", "timed out")) for r in rows)
