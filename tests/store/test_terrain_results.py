"""Per-terrain results (schema 2) and reading and migrating schema 1 stores."""

from __future__ import annotations

import hashlib
import json
import sqlite3
from pathlib import Path

import pytest

from rgdsl.diag import StoreError
from rgdsl.store import EvaluationRecord, SearchMeta, Store, TerrainResult, evaluator_key

FLAT = {"profile": "quick", "terrain_hash": "f1"}
RIDGED = {"profile": "quick", "terrain_hash": "r1"}

#: schema 1 exactly as rgdsl 0.2 wrote it (the file format, not this rgdsl's code)
V1_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE evaluations (
    eval_index INTEGER PRIMARY KEY, iteration INTEGER NOT NULL, design_hash TEXT NOT NULL,
    rule_names TEXT NOT NULL, rule_indices TEXT NOT NULL, reward REAL,
    reason TEXT NOT NULL DEFAULT '', eval_seed INTEGER NOT NULL,
    wall_time REAL NOT NULL DEFAULT 0, worker TEXT NOT NULL DEFAULT '',
    finished_at TEXT NOT NULL, reused_from INTEGER, info TEXT NOT NULL DEFAULT '{}'
);
CREATE INDEX evaluations_cache ON evaluations (design_hash, eval_seed);
CREATE TABLE checkpoints (
    next_index INTEGER PRIMARY KEY, iterations_done INTEGER NOT NULL, backend TEXT NOT NULL,
    created TEXT NOT NULL, state BLOB NOT NULL
);
CREATE TABLE training (
    iteration INTEGER PRIMARY KEY, loss REAL NOT NULL, prediction_error REAL NOT NULL,
    epsilon REAL
);
"""


def _meta(**changes: object) -> SearchMeta:
    base = dict(
        grammar_name="standard",
        grammar_hash="abc",
        grammar_text="",
        terrain="flat",
        evaluator_config=FLAT,
        search_config={},
        backend="random",
        seed=0,
    )
    return SearchMeta(**{**base, **changes})


def _multi_meta() -> SearchMeta:
    return _meta(
        terrain="flat,ridged",
        evaluator_config={
            "combine": "mean",
            "terrains": [
                {"terrain": "flat", "identity": FLAT},
                {"terrain": "ridged", "identity": RIDGED},
            ],
        },
    )


def _rec(i: int, design: str, reward: float | None, seed: int = 7) -> EvaluationRecord:
    return EvaluationRecord(
        i, i, design, ("r",), (0,), reward, "" if reward is not None else "bad", seed
    )


def _part(design: str, key: dict, terrain: str, reward: float | None, i: int) -> TerrainResult:
    return TerrainResult(design, terrain, evaluator_key(key), 7, reward, "", i)


def test_a_one_terrain_search_stores_each_evaluation_as_its_terrain_result(tmp_path: Path):
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_rec(0, "h0", 4.5))
        store.add_evaluation(_rec(1, "h1", None))
        rows = list(store.iter_terrain_results())
        assert store.evaluators() == [("flat", evaluator_key(FLAT), FLAT)]
    assert [(r.design_hash, r.terrain, r.reward, r.reason, r.eval_index) for r in rows] == [
        ("h0", "flat", 4.5, "", 0),
        ("h1", "flat", None, "bad", 1),
    ]


def test_a_multi_terrain_search_stores_the_parts_it_is_given(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _multi_meta()) as store:
        parts = (_part("h0", FLAT, "flat", 5.0, 0), _part("h0", RIDGED, "ridged", 4.0, 0))
        store.add_evaluation(_rec(0, "h0", 4.5), parts)
        store.add_evaluation(_rec(1, "h0", 4.5))  # a reuse of the same design and seed
        rows = list(store.iter_terrain_results())
        assert [label for label, _, _ in store.evaluators()] == ["flat", "ridged"]
    assert [(r.terrain, r.reward) for r in rows] == [("flat", 5.0), ("ridged", 4.0)]


def test_a_result_added_later_joins_its_terrain_and_is_idempotent(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_rec(0, "h0", 4.5))
        wall = {"profile": "quick", "terrain_hash": "w1"}
        key = store.register_evaluator("wall", wall)
        assert store.register_evaluator("wall", wall) == key
        store.add_terrain_result(TerrainResult("h0", "wall", key, 7, 4.1))
        store.add_terrain_result(TerrainResult("h0", "wall", key, 7, 9.9))
        assert store.find_terrain_result("h0", key, 7).reward == 4.1
        assert store.find_terrain_result("h0", key, 8) is None
        assert [r.terrain for r in store.iter_terrain_results()] == ["flat", "wall"]


def test_a_terrain_name_under_other_settings_is_refused(tmp_path: Path) -> None:
    with (
        Store.create(tmp_path / "r.sqlite", _meta()) as store,
        pytest.raises(StoreError, match="already holds results for terrain 'flat' under other"),
    ):
        store.register_evaluator("flat", {"profile": "paper"})


def test_a_store_with_a_malformed_terrain_list_is_not_created(tmp_path: Path) -> None:
    bad = _meta(evaluator_config={"combine": "mean", "terrains": [{"terrain": 3}]})
    with pytest.raises(StoreError, match="lists a terrain that is not"):
        Store.create(tmp_path / "r.sqlite", bad)


def test_a_damaged_terrain_row_is_a_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "r.sqlite"
    with Store.create(path, _meta()) as store:
        store.add_evaluation(_rec(0, "h0", 4.5))
    run_sql(path, "UPDATE terrain_results SET reward = 'high'")
    with (
        Store.open(path) as store,
        pytest.raises(StoreError, match="row rowid = 1 of table 'terrain_results' is damaged"),
    ):
        list(store.iter_terrain_results())


# -- schema 1 ----------------------------------------------------------------------------------


def _v1_store(path: Path) -> Path:
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA journal_mode=WAL")  # as rgdsl wrote every store
    conn.executescript(V1_SCHEMA)
    rows = {**_meta().to_rows(), "schema_version": "1"}
    conn.executemany("INSERT INTO meta VALUES (?, ?)", rows.items())
    for i, (design, reward, reused) in enumerate(
        [("h0", 4.5, None), ("h1", None, None), ("h0", 4.5, 0)]
    ):
        conn.execute(
            "INSERT INTO evaluations VALUES (?, ?, ?, '[\"r\"]', '[0]', ?, ?, 7, 1.5, 'pid1', "
            "'2026-01-01T00:00:00', ?, '{}')",
            (i, i, design, reward, "" if reward is not None else "self-collision", reused),
        )
    conn.commit()
    conn.close()
    return path


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


EXPECTED_V1_ROWS = [("h0", "flat", 4.5, "", 0, 1.5), ("h1", "flat", None, "self-collision", 1, 1.5)]


def _terrain_rows(store: Store) -> list[tuple]:
    return [
        (r.design_hash, r.terrain, r.reward, r.reason, r.eval_index, r.wall_time)
        for r in store.iter_terrain_results()
    ]


def test_a_schema_1_store_reads_with_its_evaluations_as_terrain_results(tmp_path: Path):
    path = _v1_store(tmp_path / "old.sqlite")
    before = _digest(path)
    with Store.open(path) as store:
        assert [r.reward for r in store.iter_evaluations()] == [4.5, None, 4.5]
        assert _terrain_rows(store) == EXPECTED_V1_ROWS
        assert store.evaluators() == [("flat", evaluator_key(FLAT), FLAT)]
    assert _digest(path) == before  # reading never changes the file
    conn = sqlite3.connect(path)
    assert conn.execute("SELECT value FROM meta WHERE key='schema_version'").fetchone() == ("1",)
    conn.close()


def test_a_schema_1_store_opened_for_writing_is_migrated_in_place(tmp_path: Path) -> None:
    path = _v1_store(tmp_path / "old.sqlite")
    store, resumed = Store.open_or_create(path, _meta())
    with store:
        assert resumed
        store.add_evaluation(_rec(3, "h2", 5.0))
    with Store.open(path) as store:
        assert store._meta_value("schema_version") == 3
        assert _terrain_rows(store) == [*EXPECTED_V1_ROWS, ("h2", "flat", 5.0, "", 3, 0.0)]


def run_sql(path: Path, statement: str) -> None:
    """Change a store file behind the Store's back, as damage or a crafted state would."""
    conn = sqlite3.connect(path)
    conn.execute(statement)
    conn.commit()
    conn.close()


def fail_the_migrations_last_statement(path: Path) -> None:
    """Make the schema version update, a migration's last statement, abort."""
    run_sql(
        path, "CREATE TRIGGER no_update BEFORE UPDATE ON meta BEGIN SELECT RAISE(ABORT, 'no'); END"
    )


def test_a_migration_that_fails_leaves_the_store_at_schema_1(tmp_path: Path) -> None:
    path = _v1_store(tmp_path / "old.sqlite")
    fail_the_migrations_last_statement(path)
    with pytest.raises(StoreError):
        Store.open(path, write=True)
    conn = sqlite3.connect(path)
    tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    version = conn.execute("SELECT value FROM meta WHERE key='schema_version'").fetchone()
    conn.close()
    assert "terrain_results" not in tables and version == ("1",)


def test_a_store_of_a_newer_schema_is_refused_with_the_versions(tmp_path: Path) -> None:
    path = tmp_path / "r.sqlite"
    Store.create(path, _meta()).close()
    run_sql(path, "UPDATE meta SET value = '4' WHERE key = 'schema_version'")
    with pytest.raises(StoreError, match="results store schema 4, this rgdsl reads 1, 2, 3"):
        Store.open(path)


def test_meta_lists_the_terrains_of_a_search() -> None:
    assert _meta().terrain_evaluators() == [("flat", FLAT)]
    assert _meta().combine is None
    multi = _multi_meta()
    assert multi.terrain_evaluators() == [("flat", FLAT), ("ridged", RIDGED)]
    assert multi.combine == "mean"
    assert json.loads(multi.to_rows()["terrain"]) == "flat,ridged"
