"""Fuzzing stores: whatever a store file holds, every reader gives a result or a clean error.

A real store (a finished ``rgc search``) is mutated two ways: column values replaced by
arbitrary ones (any SQLite type, broken and hostile JSON, deep nesting, path tricks) or rows
deleted, and raw bytes of the file overwritten or cut off. Then every reader runs: the
``Store`` API, ``rgc results`` (summary and CSV), ``rgc best`` (list and ``-o``) and resuming
with ``rgc search --store``. A reader may succeed or fail with a StoreError (exit code 1, one
``error: <store>: ...`` line), never with any other exception: RGDSL_TRACEBACK makes an
unexpected one propagate here instead of becoming the CLI's "internal error" paragraph.

The default run tries a fixed, small set of inputs (``derandomize``); ``-m fuzz`` runs the
long, random variant.
"""

from __future__ import annotations

import os
import shutil
import sqlite3
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rgdsl.cli.main import main

from rgdsl.diag import RgError
from rgdsl.search import Outcome
from rgdsl.store import Store

#: (table, column) pairs a mutation may hit
COLUMNS = [
    ("meta", "key"),
    ("meta", "value"),
    *(
        ("evaluations", c)
        for c in (
            "eval_index iteration design_hash rule_names rule_indices reward reason eval_seed "
            "wall_time worker finished_at reused_from info"
        ).split()
    ),
    *(("checkpoints", c) for c in ("next_index", "iterations_done", "backend", "state")),
    *(("evaluators", c) for c in ("key", "terrain", "identity")),
    *(
        ("terrain_results", c)
        for c in (
            "design_hash evaluator eval_seed reward reason eval_index wall_time worker finished_at"
        ).split()
    ),
]

#: text that is almost what a column holds, or hostile
SNIPPETS = [
    "",
    "[",
    "{",
    "[]",
    "{}",
    "null",
    "true",
    "-1",
    "0",
    "1e999",
    "NaN",
    '"text"',
    "[0, 999]",
    "[-3]",
    '["a"]',
    "[1.5]",
    '{"a": [1, {"b": null}]}',
    "../../escaped",
    "/etc/passwd",
    "\x1b[2J",
    "[" * 5000,
    "9" * 5000,
    '{"format": "rgdsl-checkpoint", "version": 1}',
    '{"format": "rgdsl-checkpoint", "version": 1, "backend": "random", "iterations_done": 1,'
    ' "rng": {}, "state": {}}',
]

VALUES = st.one_of(
    st.none(),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=40),
    st.binary(max_size=40),
    st.sampled_from(SNIPPETS),
    st.binary(min_size=1, max_size=20).map(lambda b: ("not UTF-8", b)),  # TEXT of any bytes
)

COLUMN_EDITS = st.lists(
    st.one_of(
        st.tuples(st.just("set"), st.sampled_from(COLUMNS), st.integers(0, 40), VALUES),
        st.tuples(
            st.just("delete"),
            st.sampled_from(
                ["meta", "evaluations", "checkpoints", "evaluators", "terrain_results"]
            ),
            st.integers(0, 40),
            st.none(),
        ),
    ),
    min_size=1,
    max_size=4,
)

BYTE_EDITS = st.tuples(
    st.lists(st.tuples(st.integers(0, 2**20), st.integers(0, 255)), min_size=1, max_size=12),
    st.one_of(st.none(), st.integers(0, 2**20)),
)


def _stub_reward(self, state, seed: int) -> Outcome:
    return Outcome(state.graph.number_of_nodes() / 10.0 + (seed % 7) * 1e-3, "")


def _edit_columns(path: Path, edits: list[tuple[str, Any, int, Any]]) -> None:
    conn = sqlite3.connect(path)
    try:
        for kind, target, row, value in edits:
            table = target[0] if kind == "set" else target
            rowids = [r[0] for r in conn.execute(f"SELECT rowid FROM {table} ORDER BY rowid")]
            if not rowids:
                continue
            rowid = rowids[row % len(rowids)]
            try:
                if kind == "set":
                    cast = "CAST(? AS TEXT)" if isinstance(value, tuple) else "?"
                    value = value[1] if isinstance(value, tuple) else value
                    conn.execute(
                        f"UPDATE {table} SET {target[1]} = {cast} WHERE rowid = ?", (value, rowid)
                    )
                else:
                    conn.execute(f"DELETE FROM {table} WHERE rowid = ?", (rowid,))
            except sqlite3.IntegrityError:
                continue  # NOT NULL, a duplicate key: SQLite itself refuses such a store
        conn.commit()
    finally:
        conn.close()


def _edit_bytes(path: Path, edit: tuple[list[tuple[int, int]], int | None]) -> None:
    writes, cut = edit
    data = bytearray(path.read_bytes())
    for offset, byte in writes:
        data[offset % len(data)] = byte
    if cut is not None:
        del data[cut % len(data) :]
    path.write_bytes(bytes(data))


def _read_with_the_api(path: Path) -> None:
    with Store.open(path) as store:
        store.meta  # noqa: B018
        list(store.iter_evaluations())
        list(store.iter_training())
        store.last_checkpoint()
        store.count_evaluations()
        for rec in store.iter_evaluations(start=2):
            store.find_cached(rec.design_hash, rec.eval_seed)
        for _, key, _ in store.evaluators():
            list(store.iter_terrain_results())
            store.find_terrain_result("h", key, 0)


def _check_every_reader(path: Path, work: Path, search_args: tuple[str, ...]) -> None:
    try:
        _read_with_the_api(path)
    except RgError:
        pass
    commands = [
        ("results", str(path)),
        ("results", str(path), "--csv"),
        ("best", str(path)),
        ("best", str(path), "-o", str(work / "designs")),
        ("best", str(path), "--combine", "mean"),
        ("pareto", str(path)),
        (*search_args, "--store", str(path)),  # last: it may repair or extend the store
    ]
    for args in commands:
        result = CliRunner().invoke(main, list(args), catch_exceptions=False)
        assert result.exit_code in (0, 1), (args, result.output)
        if result.exit_code == 1:
            last = result.stderr.strip().splitlines()[-1]
            assert last.startswith(f"error: {path}: "), (args, last)
        for written in (work / "designs").glob("*"):
            assert written.name.startswith("best-") and written.suffix == ".json", written


def _fuzz(pristine: Path, search_args: tuple[str, ...], damage: Callable[[Path], None]) -> None:
    with tempfile.TemporaryDirectory() as folder, pytest.MonkeyPatch.context() as mp:
        mp.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _stub_reward)
        mp.setenv("RGDSL_TRACEBACK", "1")
        work = Path(folder)
        path = Path(shutil.copy(pristine, work / "run.sqlite"))
        damage(path)
        _check_every_reader(path, work, search_args)
        assert sorted(p.name for p in work.iterdir() if p.name != "designs")[0] == "run.sqlite"
        assert all(p.parent == work for p in work.rglob("*") if p.parent.name != "designs")


QUICK = settings(
    max_examples=25,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
LONG = settings(
    max_examples=int(os.environ.get("RGDSL_FUZZ_EXAMPLES", "1000")),
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


@QUICK
@given(edits=COLUMN_EDITS)
def test_mutated_columns_give_a_result_or_a_clean_error(_pristine, search_args, edits) -> None:
    _fuzz(_pristine, search_args, lambda p: _edit_columns(p, edits))


@QUICK
@given(edit=BYTE_EDITS)
def test_mutated_bytes_give_a_result_or_a_clean_error(_pristine, search_args, edit) -> None:
    _fuzz(_pristine, search_args, lambda p: _edit_bytes(p, edit))


@pytest.mark.fuzz
@LONG
@given(edits=COLUMN_EDITS)
def test_fuzz_long_mutated_columns(_pristine, search_args, edits) -> None:
    _fuzz(_pristine, search_args, lambda p: _edit_columns(p, edits))


@pytest.mark.fuzz
@LONG
@given(edit=BYTE_EDITS)
def test_fuzz_long_mutated_bytes(_pristine, search_args, edit) -> None:
    _fuzz(_pristine, search_args, lambda p: _edit_bytes(p, edit))
