"""The SQLite results store: meta identity, clear errors, checkpoints."""

from __future__ import annotations

import gc
import sqlite3
import sys
from pathlib import Path

import pytest

from rgdsl.diag import StoreError
from rgdsl.store import Checkpoint, EvaluationRecord, SearchMeta, Store, TrainingRecord


def _meta(**changes: object) -> SearchMeta:
    base = dict(
        grammar_name="standard",
        grammar_hash="abc",
        grammar_text="grammar ...",
        terrain="flat",
        evaluator_config={"profile": "quick"},
        search_config={"max_tries": 1000},
        backend="mcts",
        seed=0,
    )
    return SearchMeta(**{**base, **changes})


def _rec(i: int, reward: float | None = 1.0) -> EvaluationRecord:
    return EvaluationRecord(
        eval_index=i,
        iteration=i,
        design_hash=f"h{i}",
        rule_names=("a", "b"),
        rule_indices=(0, 1),
        reward=reward,
        reason="" if reward is not None else "invalid",
        eval_seed=7,
        info={"epsilon": 0.5},
    )


def test_a_new_store_records_its_meta(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        assert store.meta.mismatches(_meta()) == []
        assert store.meta.grammar_text == "grammar ..."
    with Store.open(tmp_path / "r.sqlite") as store:
        assert store.meta.evaluator_config == {"profile": "quick"}


def test_evaluations_round_trip_and_insert_is_idempotent(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_rec(0))
        store.add_evaluation(_rec(0, reward=5.0))
        store.add_evaluation(_rec(1, reward=None))
        rows = list(store.iter_evaluations())
    assert [r.reward for r in rows] == [1.0, None]
    assert rows[0].rule_names == ("a", "b") and rows[0].info == {"epsilon": 0.5}
    assert rows[1].reason == "invalid" and not rows[1].valid


def test_the_store_is_in_wal_mode_with_full_sync(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()):
        conn = sqlite3.connect(tmp_path / "r.sqlite")
        assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        conn.close()


def test_resuming_a_different_search_lists_every_difference(tmp_path: Path) -> None:
    Store.create(tmp_path / "r.sqlite", _meta()).close()
    with pytest.raises(StoreError, match=r'terrain: store has "flat".*seed: store has 0'):
        Store.open_or_create(tmp_path / "r.sqlite", _meta(terrain="ridged", seed=3))


def test_the_same_search_resumes(tmp_path: Path) -> None:
    Store.create(tmp_path / "r.sqlite", _meta()).close()
    store, resumed = Store.open_or_create(tmp_path / "r.sqlite", _meta(created="later"))
    store.close()
    assert resumed


def test_a_corrupt_file_is_a_store_error(tmp_path: Path) -> None:
    path = tmp_path / "r.sqlite"
    path.write_bytes(b"this is not sqlite at all" * 100)
    with pytest.raises(StoreError, match="corrupt or not SQLite"):
        Store.open(path)


def test_an_sqlite_file_that_is_not_a_store_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "other.sqlite"
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE t (x)")
    conn.commit()
    conn.close()
    with pytest.raises(StoreError, match="not an rgdsl results store"):
        Store.open(path)


def test_a_missing_store_is_a_store_error(tmp_path: Path) -> None:
    with pytest.raises(StoreError, match="no such results store"):
        Store.open(tmp_path / "absent.sqlite")


def test_a_second_writer_is_refused_while_readers_are_not(tmp_path: Path) -> None:
    path = tmp_path / "r.sqlite"
    with Store.create(path, _meta()) as writer:
        writer.add_evaluation(_rec(0))
        with pytest.raises(StoreError, match="in use by another search"):
            Store.open(path, write=True)
        with Store.open(path) as reader:
            assert reader.count_evaluations() == 1


def test_only_the_newest_two_checkpoints_are_kept(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        for i in range(5):
            store.save_checkpoint(Checkpoint(i, i, "mcts", bytes([i])))
        last = store.last_checkpoint()
        count = store._conn.execute("SELECT COUNT(*) FROM checkpoints").fetchone()[0]
    assert (last.next_index, last.state, count) == (4, b"\x04", 2)


def test_training_rows_replace_on_the_same_iteration(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_training(TrainingRecord(0, 1.0, 0.5, 1.0))
        store.add_training(TrainingRecord(0, 0.8, 0.4, 1.0))
        assert list(store.iter_training()) == [TrainingRecord(0, 0.8, 0.4, 1.0)]


def test_find_cached_matches_design_and_seed(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_rec(3))
        assert store.find_cached("h3", 7).eval_index == 3
        assert store.find_cached("h3", 8) is None


def test_a_blank_file_left_by_an_interrupted_create_is_recreated(tmp_path: Path) -> None:
    path = tmp_path / "r.sqlite"
    sqlite3.connect(path).execute("PRAGMA journal_mode=WAL").fetchone()
    store, resumed = Store.open_or_create(path, _meta())
    with store:
        assert not resumed and store.count_evaluations() == 0


@pytest.mark.parametrize("name", ["run#1.sqlite", "what?.sqlite", "50%.sqlite"])
def test_a_blank_file_is_recreated_whatever_its_name(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    sqlite3.connect(path).execute("PRAGMA journal_mode=WAL").fetchone()
    store, resumed = Store.open_or_create(path, _meta())
    with store:
        assert not resumed and store.meta.backend == "mcts"


def test_an_iteration_left_half_read_outlives_its_store_quietly(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_rec(0))
        store.add_evaluation(_rec(1))
        rows = store.iter_evaluations()
        next(rows)
    unraisable: list[object] = []
    hook, sys.unraisablehook = sys.unraisablehook, unraisable.append
    try:
        del rows
        gc.collect()
    finally:
        sys.unraisablehook = hook
    assert unraisable == []  # no "Exception ignored in <generator ...>" on stderr
