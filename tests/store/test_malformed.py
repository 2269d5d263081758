"""A damaged or foreign store is one clear error from every command that reads stores.

Each damage is applied to a copy of a real store, then every reader runs on it: ``rgc
results`` (summary and CSV), ``rgc best`` (list and ``-o``), ``rgc plot`` and resuming with
``rgc search --store``. Each must exit 1 with one paragraph that names the store (and the row,
where one row is at fault) and says what to do; an unexpected exception would propagate here.
"""

from __future__ import annotations

import sqlite3
from collections.abc import Callable
from pathlib import Path

import pytest

from rgdsl.store import Store


def _sql(*statements: str) -> Callable[[Path], None]:
    def damage(path: Path) -> None:
        conn = sqlite3.connect(path)
        for statement in statements:
            conn.execute(statement)
        conn.commit()
        conn.close()

    return damage


def _replace_file(data: bytes) -> Callable[[Path], None]:
    def damage(path: Path) -> None:
        for extra in (path.with_name(path.name + "-wal"), path.with_name(path.name + "-shm")):
            extra.unlink(missing_ok=True)
        path.write_bytes(data)

    return damage


def _other_sqlite(path: Path) -> None:
    _replace_file(b"")(path)
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE notes (text TEXT)")
    conn.commit()
    conn.close()


#: damage -> (what it does, text the error must contain)
DAMAGES: dict[str, tuple[Callable[[Path], None], tuple[str, ...]]] = {
    "info not JSON": (
        _sql("UPDATE evaluations SET info = '{not json' WHERE eval_index = 1"),
        ("row eval_index = 1", "'info' is not valid JSON", "DELETE FROM evaluations"),
    ),
    "rule_indices not JSON": (
        _sql("UPDATE evaluations SET rule_indices = '[0, 1' WHERE eval_index = 2"),
        ("row eval_index = 2", "'rule_indices' is not valid JSON"),
    ),
    "rule_indices of text": (
        _sql("""UPDATE evaluations SET rule_indices = '["a"]' WHERE eval_index = 0"""),
        ("row eval_index = 0", "not a JSON list of rule indices"),
    ),
    "reward as text": (
        _sql("UPDATE evaluations SET reward = 'high' WHERE eval_index = 3"),
        ("row eval_index = 3", "'reward' holds the text \"high\", not a number"),
    ),
    "loss as a blob": (
        _sql("INSERT INTO training VALUES (0, x'00ff', 0.5, NULL)"),
        ("row iteration = 0", "'training'", "'loss' holds a blob of 2 bytes"),
    ),
    "meta value not JSON": (
        _sql("UPDATE meta SET value = 'seven' WHERE key = 'seed'"),
        ("meta table is damaged", "'seed' does not hold JSON", "--store"),
    ),
    "meta key missing": (
        _sql("DELETE FROM meta WHERE key = 'backend'"),
        ("meta table is damaged", "'backend' is missing"),
    ),
    "meta of the wrong type": (
        _sql("UPDATE meta SET value = '\"0\"' WHERE key = 'seed'"),
        ("'seed' should hold an integer",),
    ),
    "no schema version": (
        _sql("DELETE FROM meta WHERE key = 'schema_version'"),
        ("not an rgdsl results store", "no schema version"),
    ),
    "a column dropped": (
        _sql("ALTER TABLE evaluations DROP COLUMN info"),
        ("table 'evaluations' has no column 'info'",),
    ),
    "text not UTF-8": (
        _sql("UPDATE evaluations SET reason = CAST(x'80ff' AS TEXT) WHERE eval_index = 1"),
        ("text that is not UTF-8", "--store"),
    ),
    "another SQLite file": (_other_sqlite, ("not an rgdsl results store",)),
    "not SQLite": (_replace_file(b"PK\x03\x04" + b"zip" * 2000), ("corrupt or not SQLite",)),
}

READERS: dict[str, tuple[str, ...]] = {
    "results": ("results", "{store}"),
    "results --csv": ("results", "{store}", "--csv"),
    "best": ("best", "{store}"),
    "best -o": ("best", "{store}", "-o", "{tmp}/designs"),
    "plot": ("plot", "{store}", "-o", "{tmp}/curve.png"),
    "search resume": ("<search>", "--store", "{store}"),
}


#: damages of a table only some readers read (the others must still succeed)
ONLY_READ_BY = {"loss as a blob": {"plot"}}


@pytest.mark.parametrize("reader", sorted(READERS))
@pytest.mark.parametrize("damage", sorted(DAMAGES))
def test_every_reader_gives_one_clear_error(
    real_store: Path, tmp_path: Path, rgc, search_args, damage: str, reader: str
) -> None:
    apply, expected = DAMAGES[damage]
    apply(real_store)
    args = [a.format(store=real_store, tmp=tmp_path) for a in READERS[reader]]
    if args[0] == "<search>":
        args[:1] = search_args
    result = rgc(*args)
    if reader not in ONLY_READ_BY.get(damage, READERS):
        assert result.exit_code == 0, result.output
        return
    assert result.exit_code == 1, result.output
    message = result.stderr.strip().splitlines()[-1]
    assert message.startswith(f"error: {real_store}: "), message
    for text in expected:
        assert text in message, message


def test_a_garbage_checkpoint_stops_only_the_resume(real_store: Path, rgc, search_args) -> None:
    _sql("UPDATE checkpoints SET state = x'deadbeef'")(real_store)
    assert rgc("results", real_store).exit_code == 0
    assert rgc("best", real_store).exit_code == 0
    result = rgc(*search_args, "--store", real_store)
    assert result.exit_code == 1
    message = result.stderr.strip().splitlines()[-1]
    assert message.startswith(f"error: {real_store}: its checkpoint")
    assert "not checkpoint JSON" in message and "DELETE FROM checkpoints" in message


def test_a_checkpoint_row_of_the_wrong_types_is_a_clear_error(
    real_store: Path, rgc, search_args
) -> None:
    _sql("UPDATE checkpoints SET iterations_done = 'many'")(real_store)
    result = rgc(*search_args, "--store", real_store)
    assert result.exit_code == 1
    assert f"error: {real_store}: its checkpoint row" in result.stderr
    assert "'iterations_done' holds the text" in result.stderr


def test_deleting_the_checkpoints_as_the_error_says_resumes_the_search(
    real_store: Path, rgc, search_args
) -> None:
    _sql("UPDATE checkpoints SET state = x'80049500'")(real_store)  # an old-format pickle
    assert "is a pickle" in rgc(*search_args, "--store", real_store).output
    _sql("DELETE FROM checkpoints")(real_store)
    with Store.open(real_store) as store:
        before = [(r.eval_index, r.design_hash, r.reward) for r in store.iter_evaluations()]
    longer = [*search_args]
    longer[longer.index("-n") + 1] = "6"
    result = rgc(*longer, "--store", real_store)
    assert result.exit_code == 0, result.output
    assert "6 iterations" in result.output
    with Store.open(real_store) as store:
        after = [(r.eval_index, r.design_hash, r.reward) for r in store.iter_evaluations()]
    assert after[: len(before)] == before and len(after) > len(before)


@pytest.mark.parametrize(
    "crafted", ["../../escaped", "/etc/rgdsl-owned", "..", "a/../../b", "\x1b[2J\\x.."]
)
def test_best_names_files_from_a_crafted_hash_inside_the_folder(
    real_store: Path, tmp_path: Path, rgc, crafted: str
) -> None:
    conn = sqlite3.connect(real_store)
    conn.execute("UPDATE evaluations SET design_hash = ?", (crafted,))
    conn.commit()
    conn.close()
    out = tmp_path / "deep" / "er" / "designs"
    out.parent.mkdir(parents=True)
    result = rgc("best", real_store, "-o", out)
    assert result.exit_code == 0, result.output
    written = sorted(p for p in tmp_path.rglob("*") if p.is_file() and p != real_store)
    written = [p for p in written if not p.name.startswith("run.sqlite")]
    assert written and all(p.parent == out for p in written), written
    assert all(p.name.startswith("best-01-") for p in written)
    assert "\x1b" not in result.output


def test_best_refuses_a_stored_derivation_that_does_not_replay(
    real_store: Path, tmp_path: Path, rgc
) -> None:
    _sql("UPDATE evaluations SET rule_indices = '[0, 999]'")(real_store)
    result = rgc("best", real_store, "-o", tmp_path / "designs")
    assert result.exit_code == 1
    assert f"error: {real_store}: evaluation" in result.output
    assert "does not replay" in result.output and "out of range" in result.output
