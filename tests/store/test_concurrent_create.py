"""Two searches started at the same moment on a new store: one creates it, neither loses a row.

Each trial starts two processes that wait on a barrier, then both ``Store.open_or_create`` the
same new path and write one evaluation. A writer refused because the other holds the store
("in use by another search") tries again until it gets it, as a user would. Every trial must
end with no other exception, one store with the full schema and both rows, and exactly one of
the two having created it. With ``hard_links=False`` the children run as on a filesystem
without hard links (``os.link`` fails), which takes the store's fallback path.
"""

from __future__ import annotations

import errno
import multiprocessing
import os
import sqlite3
import time
import traceback
from pathlib import Path
from typing import Any

import pytest

from rgdsl.diag import StoreError
from rgdsl.store import EvaluationRecord, SearchMeta, Store

TRIALS = 20
TABLES = {"meta", "evaluations", "checkpoints", "training", "evaluators", "terrain_results"}


def _meta() -> SearchMeta:
    return SearchMeta("toy", "toy-v1", "", "toy", {}, {"max_tries": 3}, "random", 0)


def _no_link(src: object, dst: object) -> None:
    raise OSError(errno.EPERM, "hard links not supported here")


def _writer(path: str, tag: int, hard_links: bool, barrier: Any, results: Any) -> None:
    if not hard_links:
        os.link = _no_link  # this forked child only
    try:
        barrier.wait(timeout=30)
        deadline = time.monotonic() + 30
        while True:
            try:
                store, resumed = Store.open_or_create(path, _meta())
                break
            except StoreError as err:
                if "in use by another search" not in str(err) or time.monotonic() > deadline:
                    raise
                time.sleep(0.001)  # the other writer holds it: take turns
        with store:
            store.add_evaluation(
                EvaluationRecord(tag, tag, f"h{tag}", ("a",), (0,), float(tag), "", 7)
            )
        results.put((tag, "ok", resumed))
    except BaseException:
        results.put((tag, "error", traceback.format_exc()))


def run_trial(path: Path, ctx: Any, *, hard_links: bool = True) -> list[str]:
    """Problems of one trial (empty when it went right)."""
    barrier, results = ctx.Barrier(2), ctx.Queue()
    procs = [
        ctx.Process(target=_writer, args=(str(path), t, hard_links, barrier, results))
        for t in (0, 1)
    ]
    for p in procs:
        p.start()
    outcomes = [results.get(timeout=60) for _ in procs]
    for p in procs:
        p.join(timeout=60)
    problems = [f"writer {tag}: {detail}" for tag, kind, detail in outcomes if kind == "error"]
    if problems:
        return problems
    if sorted(resumed for _, _, resumed in outcomes) != [False, True]:
        problems.append(f"expected one creator and one resumer, got {outcomes}")
    conn = sqlite3.connect(path)
    try:
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        rows = (
            sorted(r[0] for r in conn.execute("SELECT eval_index FROM evaluations"))
            if "evaluations" in tables
            else []
        )
    finally:
        conn.close()
    if tables != TABLES:
        problems.append(f"tables {sorted(tables)}")
    if rows != [0, 1]:
        problems.append(f"rows {rows} (both writers reported success)")
    return problems


@pytest.mark.skipif(
    "fork" not in multiprocessing.get_all_start_methods(), reason="needs fork to stay fast"
)
@pytest.mark.parametrize("hard_links", [True, False], ids=["link", "no-link-fallback"])
def test_simultaneous_creates_of_one_store_lose_nothing(tmp_path: Path, hard_links: bool) -> None:
    ctx = multiprocessing.get_context("fork")
    failures = {}
    for trial in range(TRIALS):
        problems = run_trial(tmp_path / f"run{trial}.sqlite", ctx, hard_links=hard_links)
        if problems:
            failures[trial] = problems
    assert not failures, f"{len(failures)} of {TRIALS} trials went wrong: {failures}"
    assert not list(tmp_path.glob(".*.creating")), "a temporary file was left behind"
