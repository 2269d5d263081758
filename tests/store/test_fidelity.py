"""Which fidelity produced each result (schema 3), and reading and migrating schema 2 stores."""

from __future__ import annotations

import hashlib
import sqlite3
from pathlib import Path

import pytest
from test_terrain_results import FLAT, V1_SCHEMA, _meta, fail_the_migrations_last_statement, run_sql

from rgdsl.diag import StoreError
from rgdsl.store import EvaluationRecord, Store, evaluator_key

#: the tables schema 2 added, exactly as rgdsl wrote them (the file format, not this code)
V2_TABLES = """
CREATE TABLE evaluators (
    key TEXT PRIMARY KEY, terrain TEXT NOT NULL UNIQUE, identity TEXT NOT NULL
);
CREATE TABLE terrain_results (
    design_hash TEXT NOT NULL, evaluator TEXT NOT NULL, eval_seed INTEGER NOT NULL,
    reward REAL, reason TEXT NOT NULL DEFAULT '', eval_index INTEGER,
    wall_time REAL NOT NULL DEFAULT 0, worker TEXT NOT NULL DEFAULT '',
    finished_at TEXT NOT NULL, PRIMARY KEY (design_hash, evaluator, eval_seed)
);
"""


def _screened(i: int, design: str, screen: float, stopped: int | None = 16) -> EvaluationRecord:
    return EvaluationRecord(
        i,
        i,
        design,
        ("r",),
        (0,),
        None,
        "screened out: below the bar",
        7,
        fidelity="screen",
        screen_reward=screen,
        stopped_at=stopped,
    )


def _full(i: int, design: str, reward: float, screen: float | None = None) -> EvaluationRecord:
    return EvaluationRecord(i, i, design, ("r",), (0,), reward, "", 7, screen_reward=screen)


def _v2_store(path: Path) -> Path:
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA journal_mode=WAL")
    conn.executescript(V1_SCHEMA + V2_TABLES)
    rows = {**_meta().to_rows(), "schema_version": "2"}
    conn.executemany("INSERT INTO meta VALUES (?, ?)", rows.items())
    key = evaluator_key(FLAT)
    conn.execute(
        "INSERT INTO evaluators VALUES (?, 'flat', ?)",
        (key, '{"profile": "quick", "terrain_hash": "f1"}'),
    )
    conn.execute(
        "INSERT INTO evaluations VALUES (0, 0, 'h0', '[\"r\"]', '[0]', 4.5, '', 7, 1.5, 'pid1', "
        "'2026-01-01T00:00:00', NULL, '{}')"
    )
    conn.execute(
        "INSERT INTO terrain_results VALUES ('h0', ?, 7, 4.5, '', 0, 1.5, 'pid1', "
        "'2026-01-01T00:00:00')",
        (key,),
    )
    conn.commit()
    conn.close()
    return path


def test_a_screened_out_evaluation_reads_back_without_a_reward(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_screened(0, "h0", 4.003))
        (rec,) = store.iter_evaluations()
    assert (rec.fidelity, rec.reward, rec.screen_reward, rec.stopped_at) == (
        "screen",
        None,
        4.003,
        16,
    )
    assert rec.screened_out and not rec.valid


def test_a_confirmed_evaluation_keeps_both_its_scores(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_full(0, "h0", 5.2, screen=4.4))
        (rec,) = store.iter_evaluations()
    assert (rec.fidelity, rec.reward, rec.screen_reward) == ("full", 5.2, 4.4)


def test_only_full_fidelity_results_become_terrain_results(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_screened(0, "h0", 4.003))
        store.add_evaluation(_full(1, "h1", 5.2, screen=4.4))
        assert [r.design_hash for r in store.iter_terrain_results()] == ["h1"]


def test_a_schema_2_store_reads_as_full_fidelity_and_is_left_untouched(tmp_path: Path) -> None:
    path = _v2_store(tmp_path / "old.sqlite")
    before = hashlib.sha256(path.read_bytes()).hexdigest()
    with Store.open(path) as store:
        (rec,) = store.iter_evaluations()
        assert (rec.reward, rec.fidelity, rec.screen_reward, rec.stopped_at) == (
            4.5,
            "full",
            None,
            None,
        )
        assert store.find_cached("h0", 7) == rec
    assert hashlib.sha256(path.read_bytes()).hexdigest() == before


def test_a_schema_2_store_opened_for_writing_is_migrated_to_schema_3(tmp_path: Path) -> None:
    path = _v2_store(tmp_path / "old.sqlite")
    store, resumed = Store.open_or_create(path, _meta())
    with store:
        assert resumed
        store.add_evaluation(_screened(1, "h1", 4.0))
    with Store.open(path) as store:
        assert store._meta_value("schema_version") == 3
        rows = [(r.eval_index, r.fidelity, r.reward) for r in store.iter_evaluations()]
    assert rows == [(0, "full", 4.5), (1, "screen", None)]


def test_a_failed_migration_leaves_a_schema_2_store_as_it_was(tmp_path: Path) -> None:
    path = _v2_store(tmp_path / "old.sqlite")
    fail_the_migrations_last_statement(path)
    with pytest.raises(StoreError):
        Store.open(path, write=True)
    conn = sqlite3.connect(path)
    columns = {r[1] for r in conn.execute("PRAGMA table_info(evaluations)")}
    conn.close()
    assert "fidelity" not in columns


def test_a_fidelity_the_store_never_writes_is_a_damaged_row(tmp_path: Path) -> None:
    path = tmp_path / "r.sqlite"
    with Store.create(path, _meta()) as store:
        store.add_evaluation(_full(0, "h0", 5.2))
    run_sql(path, "UPDATE evaluations SET fidelity = 'guess'")
    with (
        Store.open(path) as store,
        pytest.raises(StoreError, match=r"row eval_index = 0.*fidelity"),
    ):
        list(store.iter_evaluations())
