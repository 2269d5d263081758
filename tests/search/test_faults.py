"""Faults a search survives, each caused for real: dead workers, hung evaluations, a killed
driver. The evaluator is the toy reward with failures on cue (``faulty.FaultyEvaluator``)."""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest
from faulty import FaultyEvaluator, attempt_pids, attempts

from rgdsl.search import FaultPolicy, Outcome, get_backend, run_search
from rgdsl.search.base import eval_seed
from rgdsl.search.executors import ProcessPool, SerialExecutor
from rgdsl.search.toy import toy_reward
from rgdsl.store import Store

HERE = Path(__file__).parent


def _random(space):
    cls = get_backend("random")
    return cls(space, cls.config_from_dict({"max_tries": 50}), seed=0)


def _rows(store) -> list[tuple]:
    return [(r.eval_index, r.rule_indices, r.reward) for r in store.iter_evaluations()]


def _search(space, store, evaluate, executor, *, iterations=4, **kw) -> None:
    run_search(
        _random(space),
        space,
        evaluate,
        store,
        iterations=iterations,
        seed=0,
        workers=2,
        executor=executor,
        **kw,
    )


def _serial(space, new_store, evaluate=toy_reward, **kw) -> list[tuple]:
    store = new_store(_random(space), batch=2, name="serial.sqlite")
    _search(space, store, evaluate, SerialExecutor(), **kw)
    return _rows(store)


@pytest.fixture
def log(tmp_path: Path) -> Path:
    path = tmp_path / "log"
    path.mkdir()
    return path


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie is dead
        return f.read().split()[2] != "Z"


def _wait_for(condition, what: str, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"gave up waiting for {what}")
        time.sleep(0.1)


SECOND = eval_seed(0, 1)  # evaluation 1's seed: the one that fails


@pytest.mark.parametrize("how", ["sigkill", "segv"])
def test_a_worker_that_dies_is_replaced_and_its_evaluation_run_again(
    space, new_store, log, how
) -> None:
    store = new_store(_random(space), batch=2)
    evaluate = FaultyEvaluator(str(log), frozenset({SECOND}), how=how, crashes=1)
    pool = ProcessPool(2)
    try:
        _search(space, store, evaluate, pool)
    finally:
        pool.shutdown()
    assert _rows(store) == _serial(space, new_store)
    tries = attempts(log)
    assert tries.pop(SECOND) == 2  # died once, then succeeded
    assert set(tries.values()) == {1}  # nothing else was run twice


def test_an_evaluation_whose_worker_always_dies_fails_after_the_retries(
    space, new_store, log
) -> None:
    store = new_store(_random(space), batch=2)
    evaluate = FaultyEvaluator(str(log), frozenset({SECOND}), how="segv")
    pool = ProcessPool(2)
    try:
        _search(space, store, evaluate, pool)
    finally:
        pool.shutdown()
    failed = next(r for r in store.iter_evaluations() if r.eval_index == 1)
    assert failed.reward is None
    assert failed.reason.startswith("worker died: worker pid ")
    assert "killed by SIGSEGV (3 attempts)" in failed.reason
    assert attempts(log)[SECOND] == 3  # the first try and the default 2 retries
    # the backend saw an invalid result, as if the design had been rejected
    unstable = FaultyEvaluator(str(log / "x"), frozenset({SECOND}), how="unstable")
    (log / "x").mkdir()
    assert _rows(store) == _serial(space, new_store, unstable)


def test_the_number_of_retries_is_a_setting(space, new_store, log) -> None:
    store = new_store(_random(space), batch=2)
    evaluate = FaultyEvaluator(str(log), frozenset({SECOND}), how="sigkill")
    pool = ProcessPool(2)
    try:
        _search(space, store, evaluate, pool, faults=FaultPolicy(retries=0))
    finally:
        pool.shutdown()
    assert attempts(log)[SECOND] == 1
    assert "(1 attempts)" in next(r.reason for r in store.iter_evaluations() if r.eval_index == 1)


def test_a_hung_evaluation_times_out_and_its_worker_is_replaced(space, new_store, log) -> None:
    store = new_store(_random(space), batch=2)
    evaluate = FaultyEvaluator(str(log), frozenset({SECOND}), how="hang")
    pool = ProcessPool(2)
    try:
        _search(space, store, evaluate, pool, faults=FaultPolicy(eval_timeout=5.0))
    finally:
        pool.shutdown()
    hung = next(r for r in store.iter_evaluations() if r.eval_index == 1)
    assert (hung.reward, hung.reason) == (None, "timed out: no result within 5 s")
    assert attempts(log)[SECOND] == 1  # a hang is not retried
    hung_pid = int((log / f"attempt-{SECOND}-0").read_text())
    assert not _alive(hung_pid)
    unstable = FaultyEvaluator(str(log / "x"), frozenset({SECOND}), how="unstable")
    (log / "x").mkdir()
    assert _rows(store) == _serial(space, new_store, unstable)


def test_an_unstable_simulation_is_a_result_never_a_retry(space, new_store, log) -> None:
    store = new_store(_random(space), batch=2)
    evaluate = FaultyEvaluator(str(log), frozenset({SECOND}), how="unstable")
    pool = ProcessPool(2)
    try:
        _search(space, store, evaluate, pool)
    finally:
        pool.shutdown()
    rec = next(r for r in store.iter_evaluations() if r.eval_index == 1)
    assert (rec.reward, rec.reason) == (None, "simulation unstable: NaN in qacc")
    assert attempts(log)[SECOND] == 1


def test_a_broken_standard_process_pool_is_rebuilt(space, new_store, log) -> None:
    store = new_store(_random(space), batch=2)
    evaluate = FaultyEvaluator(str(log), frozenset({SECOND}), how="sigkill", crashes=1)
    pool = ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"))
    try:
        _search(space, store, evaluate, pool)
    finally:
        pool.shutdown()
    assert _rows(store) == _serial(space, new_store)
    assert attempts(log)[SECOND] == 2


def _drive(tmp_path: Path, log: Path, **cfg) -> tuple[Path, subprocess.Popen]:
    config = tmp_path / "drive.json"
    store = tmp_path / "driven.sqlite"
    config.write_text(
        json.dumps({"store": str(store), "log": str(log), "iterations": 6, "jobs": 2, **cfg})
    )
    proc = subprocess.Popen(
        [sys.executable, str(HERE / "drive.py"), str(config)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    return store, proc


def _stored(store: Path) -> int:
    if not store.exists():
        return 0
    with Store.open(store) as s:
        return s.count_evaluations()


@pytest.mark.parametrize("asynchronous", [False, True])
def test_a_killed_driver_leaves_no_workers_and_its_store_resumes_without_repeats(
    space, new_store, log, tmp_path, asynchronous
) -> None:
    """Evaluations 0 and 1 finish, 2 and 3 block (their gate is shut): SIGKILL the driver."""
    gated = [eval_seed(0, k) for k in range(2, 40)]
    store, proc = _drive(
        tmp_path, log, executor="process", gate_seeds=gated, asynchronous=asynchronous
    )
    try:
        _wait_for(lambda: _stored(store) == 2, "evaluations 0 and 1")
        _wait_for(lambda: len(attempts(log)) == 4, "evaluations 2 and 3 to start")
    finally:
        proc.kill()
    proc.wait()
    workers = attempt_pids(log)
    _wait_for(lambda: not any(_alive(pid) for pid in workers), "the workers to exit", 30)
    assert _stored(store) == 2  # nothing came from the orphans: the driver alone writes

    (log / "open").touch()
    store, proc = _drive(
        tmp_path, log, executor="process", gate_seeds=gated, asynchronous=asynchronous
    )
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 0, out
    done_before = {eval_seed(0, 0), eval_seed(0, 1)}
    tries = attempts(log)
    assert {s: tries[s] for s in done_before} == dict.fromkeys(done_before, 1)
    assert {tries[eval_seed(0, 2)], tries[eval_seed(0, 3)]} == {2}  # run again, once each
    with Store.open(store) as s:
        resumed = _rows(s)
    if not asynchronous:  # asynchronously the order results arrive in decides the search
        assert resumed == _serial(space, new_store, iterations=6)
    assert [r[0] for r in resumed] == list(range(len(resumed)))


def test_an_asynchronous_search_resumes_in_the_order_it_saw_results(space, new_store) -> None:
    whole = new_store(_random(space), batch=2, name="whole.sqlite")
    _search(space, whole, toy_reward, SerialExecutor(), iterations=8, asynchronous=True)
    assert [r.info["order"] for r in whole.iter_evaluations()] == list(range(len(_rows(whole))))

    cut = new_store(_random(space), batch=2, name="cut.sqlite")
    seen = []

    def stop_after_three(progress) -> None:
        seen.append(progress)
        if len(seen) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        _search(
            space,
            cut,
            toy_reward,
            SerialExecutor(),
            iterations=8,
            asynchronous=True,
            checkpoint_every=100,
            progress=stop_after_three,
        )
    assert 0 < len(_rows(cut)) < len(_rows(whole))
    _search(space, cut, toy_reward, SerialExecutor(), iterations=8, asynchronous=True)
    assert _rows(cut) == _rows(whole)


def test_resuming_in_the_other_mode_is_refused(space, new_store) -> None:
    from rgdsl.diag import StoreError

    store = new_store(_random(space), batch=2)

    def stop(progress) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):  # before any checkpoint
        _search(
            space,
            store,
            toy_reward,
            SerialExecutor(),
            asynchronous=True,
            checkpoint_every=100,
            progress=stop,
        )
    with pytest.raises(StoreError, match="run in asynchronous mode; resume it in asynchronous"):
        _search(space, store, toy_reward, SerialExecutor())


def test_the_pool_s_workers_exit_when_its_driver_is_killed(tmp_path) -> None:
    code = (
        "import os, sys, time\n"
        "from rgdsl.search.executors import ProcessPool\n"
        "pool = ProcessPool(2)\n"
        "futs = [pool.submit(os.getpid) for _ in range(2)]\n"
        "print(*sorted({f.result() for f in futs}), flush=True)\n"
        "time.sleep(600)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    pids = [int(p) for p in proc.stdout.readline().split()]
    assert pids and all(_alive(p) for p in pids)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    _wait_for(lambda: not any(_alive(p) for p in pids), "the workers to exit", 30)


# -- the command line -----------------------------------------------------------------------


def _cli(*args: str):
    from click.testing import CliRunner
    from rgdsl.cli.main import main

    return CliRunner().invoke(main, list(args))


def test_more_evaluation_threads_than_cores_is_refused_with_the_fix(tmp_path: Path) -> None:
    store = tmp_path / "s.sqlite"
    result = _cli("search", "standard", "-n", "1", "--threads", "100000", "--store", str(store))
    assert result.exit_code != 0
    assert "need 100000 cores; this machine has" in result.output
    assert "--executor ray" in result.output and "Traceback" not in result.output
    assert not store.exists()


def test_an_async_search_records_its_mode_and_resumes_only_in_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(
        "rgdsl.app.evaluator.SimEvaluator.__call__",
        lambda self, state, seed: Outcome(len(state.rules) / 10.0, ""),
    )
    store = str(tmp_path / "s.sqlite")
    base = ["search", "standard", "--algo", "random", "--store", store, "--profile", "tiny"]
    first = _cli(*base, "-n", "2", "--async", "--retries", "1")
    assert first.exit_code == 0, first.output
    with Store.open(store) as s:
        assert s.meta.search_config["schedule"] == "async"
        assert all("order" in r.info for r in s.iter_evaluations())
    again = _cli(*base, "-n", "3")
    assert again.exit_code != 0 and "schedule" in again.output
    assert "Traceback" not in again.output
    assert _cli(*base, "-n", "3", "--async").exit_code == 0
