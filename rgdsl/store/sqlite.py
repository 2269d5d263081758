"""A crash-proof results store: one SQLite file per search.

Durability
----------
The file is in WAL mode with ``synchronous=FULL``, and every evaluation is its own committed
transaction, written the moment it finishes. A commit in WAL mode is atomic: a process killed
with SIGKILL at any instant leaves either the whole row or none of it, and ``FULL`` also
survives an OS crash or power loss (``NORMAL`` would only survive a process crash; an fsync per
evaluation is negligible next to seconds of simulation). Checkpoints of the backend are rows
too, so the last committed one always matches the evaluations before it.

Concurrency
-----------
One writer at a time: a writing store holds an exclusive ``flock`` on the file for as long as it
is open (released by the kernel if the process dies), so two searches cannot interleave rows in
one store. Readers (``rgc results`` during a search) do not take it.

Per-terrain results
-------------------
Schema 2 adds ``evaluators`` (each single-terrain evaluator identity the store holds results
of, by :func:`~rgdsl.store.records.evaluator_key` and a terrain label) and ``terrain_results``
(one row per design, evaluator and seed). An evaluation and its terrain rows are one
transaction, so a SIGKILL never leaves a combined score without its parts. A one-terrain
search's evaluation row is its terrain row too; the store writes that row itself.

Fidelity
--------
Schema 3 adds three columns to ``evaluations``: ``fidelity`` (``full``, or ``screen`` for a
design a screening search never gave a full evaluation, whose ``reward`` is then NULL),
``screen_reward`` and ``stopped_at`` (see :class:`~rgdsl.store.records.EvaluationRecord`).
Only full-fidelity results become terrain rows, so nothing that reads scores meets a
screening one. Every evaluation of an older store is a full one.

Older stores stay readable: opened for writing (a resume, ``rgc eval-store``) they are
migrated in place in one transaction (schema 1: the terrain rows filled from the evaluations;
schema 1 and 2: the fidelity columns added, every row ``full``); opened for reading they are
left untouched, the terrain rows built in temporary tables of the connection and the fidelity
columns read as their defaults.
"""

from __future__ import annotations

import json
import os
import re
import sqlite3
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from rgdsl.diag import StoreError
from rgdsl.store.records import (
    FIDELITIES,
    Checkpoint,
    EvaluationRecord,
    SearchMeta,
    TerrainResult,
    TrainingRecord,
    evaluator_key,
)

__all__ = ["SCHEMA_VERSION", "Store"]

SCHEMA_VERSION = 3

#: the schema versions this rgdsl opens (older ones are migrated, see the module docstring)
READABLE_VERSIONS = (1, 2, 3)

_TERRAIN_SCHEMA = """
CREATE {temp}TABLE IF NOT EXISTS evaluators (
    key TEXT PRIMARY KEY,
    terrain TEXT NOT NULL UNIQUE,
    identity TEXT NOT NULL
);
CREATE {temp}TABLE IF NOT EXISTS terrain_results (
    design_hash TEXT NOT NULL,
    evaluator TEXT NOT NULL,
    eval_seed INTEGER NOT NULL,
    reward REAL,
    reason TEXT NOT NULL DEFAULT '',
    eval_index INTEGER,
    wall_time REAL NOT NULL DEFAULT 0,
    worker TEXT NOT NULL DEFAULT '',
    finished_at TEXT NOT NULL,
    PRIMARY KEY (design_hash, evaluator, eval_seed)
);
"""

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS evaluations (
    eval_index INTEGER PRIMARY KEY,
    iteration INTEGER NOT NULL,
    design_hash TEXT NOT NULL,
    rule_names TEXT NOT NULL,
    rule_indices TEXT NOT NULL,
    reward REAL,
    reason TEXT NOT NULL DEFAULT '',
    eval_seed INTEGER NOT NULL,
    wall_time REAL NOT NULL DEFAULT 0,
    worker TEXT NOT NULL DEFAULT '',
    finished_at TEXT NOT NULL,
    reused_from INTEGER,
    info TEXT NOT NULL DEFAULT '{}',
    fidelity TEXT NOT NULL DEFAULT 'full',
    screen_reward REAL,
    stopped_at INTEGER
);
CREATE INDEX IF NOT EXISTS evaluations_cache ON evaluations (design_hash, eval_seed);
CREATE TABLE IF NOT EXISTS checkpoints (
    next_index INTEGER PRIMARY KEY,
    iterations_done INTEGER NOT NULL,
    backend TEXT NOT NULL,
    created TEXT NOT NULL,
    state BLOB NOT NULL
);
CREATE TABLE IF NOT EXISTS training (
    iteration INTEGER PRIMARY KEY,
    loss REAL NOT NULL,
    prediction_error REAL NOT NULL,
    epsilon REAL
);
""" + _TERRAIN_SCHEMA.format(temp="")

#: what reading a damaged file raises (the sqlite3 module decodes TEXT values as UTF-8)
_READ_ERRORS = (sqlite3.DatabaseError, UnicodeDecodeError)

_EVAL_COLUMNS = (
    "eval_index, iteration, design_hash, rule_names, rule_indices, reward, reason, eval_seed, "
    "wall_time, worker, finished_at, reused_from, info, fidelity, screen_reward, stopped_at"
)
#: the columns schema 3 added to ``evaluations``, and how a read of an older store fills them
_FIDELITY_COLUMNS = {"fidelity": "'full'", "screen_reward": "NULL", "stopped_at": "NULL"}
#: how a migration adds them (as the schema declares them)
_FIDELITY_DDL = {
    "fidelity": "TEXT NOT NULL DEFAULT 'full'",
    "screen_reward": "REAL",
    "stopped_at": "INTEGER",
}
#: ``_EVAL_COLUMNS`` as a SELECT of a schema 1 or 2 store opened for reading
_OLD_EVAL_SELECT = _EVAL_COLUMNS.replace(
    ", fidelity, screen_reward, stopped_at",
    "".join(f", {v} AS {k}" for k, v in _FIDELITY_COLUMNS.items()),
)
_TRAINING_COLUMNS = "iteration, loss, prediction_error, epsilon"
_TERRAIN_COLUMNS = (
    "design_hash, evaluator, eval_seed, reward, reason, eval_index, wall_time, worker, finished_at"
)

#: the columns each table must have (checked on open: a store of another schema is refused)
_TABLES = {
    "meta": ("key", "value"),
    "evaluations": tuple(_EVAL_COLUMNS.split(", ")),
    "checkpoints": ("next_index", "iterations_done", "backend", "created", "state"),
    "training": tuple(_TRAINING_COLUMNS.split(", ")),
    "evaluators": ("key", "terrain", "identity"),
    "terrain_results": tuple(_TERRAIN_COLUMNS.split(", ")),
}
#: a terrain_results row with its rowid and its evaluator's terrain label first
_TERRAIN_SELECT = (
    f"SELECT t.rowid, e.terrain, {', '.join('t.' + c for c in _TERRAIN_COLUMNS.split(', '))} "
    "FROM terrain_results t JOIN evaluators e ON e.key = t.evaluator"
)
#: the tables a schema 1 store has
_V1_TABLES = ("meta", "evaluations", "checkpoints", "training")


def _expected_tables(version: Any) -> dict[str, tuple[str, ...]]:
    """The tables and columns a store of schema ``version`` must have."""
    tables = dict(_TABLES) if version != 1 else {t: _TABLES[t] for t in _V1_TABLES}
    if version in (1, 2):
        tables["evaluations"] = tuple(
            c for c in _TABLES["evaluations"] if c not in _FIDELITY_COLUMNS
        )
    return tables


def _lock(path: Path) -> int | None:
    """Take an exclusive advisory lock on ``path``; StoreError if another process holds it."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX: rely on SQLite's own locking
        return None
    try:
        fd = os.open(path, os.O_RDWR)
    except FileNotFoundError:
        raise
    except OSError as err:
        raise StoreError(
            f"{path}: cannot open the results store for writing ({err.strerror or err}). "
            f"Check that it is a file you may write, or pass a different --store."
        ) from err
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as err:
        os.close(fd)
        raise StoreError(
            f"{path}: the results store is in use by another search (it is locked). Wait for "
            f"that search to finish or stop it, or pass a different --store."
        ) from err
    return fd


def _is_current(fd: int | None, path: Path) -> bool:
    """True if the locked ``fd`` is still the file at ``path`` (not one replaced meanwhile)."""
    if fd is None:
        return True
    try:
        here, there = os.fstat(fd), os.stat(path)
    except FileNotFoundError:
        return False
    return (here.st_dev, here.st_ino) == (there.st_dev, there.st_ino)


def _fsync_dir(folder: Path) -> None:
    """Make a new directory entry durable (a power loss must not forget a created store)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - not POSIX, or a folder we may not open
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover - some filesystems refuse fsync on a folder
        pass
    finally:
        os.close(fd)


class _Exists(StoreError):
    """``create`` found the path taken (possibly by a concurrent create)."""


class Store:
    """An open results store. Use :meth:`create`, :meth:`open` or :meth:`open_or_create`.

    Creation is atomic: the schema and meta are written and committed in a temporary file in
    the same folder, which is locked and then hard-linked into place, so the path never shows
    a half-made store and two concurrent creators cannot both succeed (see
    :meth:`open_or_create`).
    """

    def __init__(self, path: Path, conn: sqlite3.Connection, lock_fd: int | None) -> None:
        self.path = path
        self._conn = conn
        self._lock_fd = lock_fd
        self._keep_checkpoints = 2
        self._own_key: tuple[str | None] | None = None  # see _single_terrain_key
        self._eval_select = _EVAL_COLUMNS  # an old store read without migrating: its defaults

    # -- opening ------------------------------------------------------------------------

    @classmethod
    def _connect(cls, path: Path, *, write: bool, lock_fd: int | None = None) -> Store:
        if write and lock_fd is None:
            lock_fd = _lock(path)
        try:
            conn = sqlite3.connect(path, timeout=10.0, isolation_level=None)
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=FULL")
        except _READ_ERRORS as err:
            if lock_fd is not None:
                os.close(lock_fd)
            raise _wrap(path, err) from err
        return cls(path, conn, lock_fd)

    @classmethod
    def create(cls, path: str | Path, meta: SearchMeta) -> Store:
        """A new, empty store at ``path`` (which must not exist) describing ``meta``."""
        path = Path(path)
        if path.exists():
            raise _Exists(f"{path}: already exists; open it to resume, or choose a new name")
        temp, lock_fd = _initialised_copy(path, meta)
        try:
            try:
                os.link(temp, path)
            except FileExistsError as err:
                raise _Exists(
                    f"{path}: already exists; open it to resume, or choose a new name"
                ) from err
            except OSError as err:  # a filesystem without hard links: an O_EXCL claim
                _claim_and_replace(temp, path, err)
        except BaseException:
            if lock_fd is not None:
                os.close(lock_fd)
            raise
        finally:
            temp.unlink(missing_ok=True)
        _fsync_dir(path.parent)
        return cls._connect(path, write=True, lock_fd=lock_fd)

    @classmethod
    def open(cls, path: str | Path, *, write: bool = False) -> Store:
        """An existing store; StoreError if it is missing, corrupt, locked or not a store."""
        path = Path(path)
        if not path.is_file():
            raise StoreError(f"{path}: no such results store")
        try:
            lock_fd = _lock(path) if write else None
        except FileNotFoundError as err:
            raise StoreError(f"{path}: no such results store") from err
        return cls._checked(path, lock_fd, write=write)

    @classmethod
    def _checked(cls, path: Path, lock_fd: int | None, *, write: bool) -> Store:
        store = cls._connect(path, write=write, lock_fd=lock_fd)
        try:
            tables = {
                r[0]
                for r in store._conn.execute("SELECT name FROM sqlite_master WHERE type='table'")
            }
            if not set(_V1_TABLES) <= tables:
                raise StoreError(
                    f"{path}: not an rgdsl results store (an SQLite file without its tables). "
                    f"Pass the .sqlite file written by `rgc search --store`."
                )
            version = store._meta_value("schema_version")
            expected = _expected_tables(version)
            for table, columns in expected.items():
                if table not in tables:
                    raise StoreError(
                        f"{path}: not an rgdsl results store of schema {SCHEMA_VERSION}: it has "
                        f"no table {table!r}. Pass the .sqlite file written by `rgc search "
                        f"--store`."
                    )
                have = {r[1] for r in store._conn.execute(f"PRAGMA table_info({table})")}
                missing = [c for c in columns if c not in have]
                if missing:
                    raise StoreError(
                        f"{path}: not an rgdsl results store of schema {SCHEMA_VERSION}: its "
                        f"table {table!r} has no column {', '.join(map(repr, missing))}. Pass "
                        f"the .sqlite file written by `rgc search --store`."
                    )
            if version is None:
                raise StoreError(
                    f"{path}: not an rgdsl results store (its meta table has no schema "
                    f"version). Pass the .sqlite file written by `rgc search --store`."
                )
            if version not in READABLE_VERSIONS or isinstance(version, bool):
                raise StoreError(
                    f"{path}: results store schema {version!r}, this rgdsl reads "
                    f"{', '.join(map(str, READABLE_VERSIONS))}. Open it with the rgdsl version "
                    f"that wrote it, or start a new search with a different --store."
                )
            meta = store.meta  # validate now rather than on first use
            if version != SCHEMA_VERSION:
                store._migrate(version, meta, temporary=not write)
        except _READ_ERRORS as err:
            store.close()
            raise _wrap(path, err) from err
        except StoreError:
            store.close()
            raise
        return store

    @classmethod
    def open_or_create(cls, path: str | Path, meta: SearchMeta) -> tuple[Store, bool]:
        """``(store, resumed)``: open and check an existing store, or create a new one.

        Safe against a concurrent call on the same path: exactly one caller creates the store
        and the other opens it (or is refused while the first holds it). An existing blank file
        (empty, or SQLite without a table: left by an rgdsl before 0.2 killed mid-create, or a
        ``touch``) is replaced, but only while its lock is held and it is still the file at
        ``path``. Raises StoreError listing every identity field that differs (another
        grammar, terrain, evaluator or search configuration, backend, seed or batch size).
        """
        path = Path(path)
        for _ in range(10):  # each retry means another process changed the path meanwhile
            if not path.exists():
                try:
                    return cls.create(path, meta), False
                except _Exists:
                    continue  # a concurrent create won: open what it made
            try:
                lock_fd = _lock(path)
            except FileNotFoundError:
                continue
            if not _is_current(lock_fd, path):
                if lock_fd is not None:
                    os.close(lock_fd)
                continue
            if _is_blank(path):
                return cls._replace_blank(path, lock_fd, meta), False
            store = cls._checked(path, lock_fd, write=True)
            diffs = store.meta.mismatches(meta)
            if diffs:
                store.close()
                raise StoreError(
                    f"{path}: this store belongs to a different search, so it cannot be "
                    f"resumed ({'; '.join(diffs)}). Use the original settings to resume, or "
                    f"pass a new --store to start a fresh search."
                )
            return store, True
        raise StoreError(
            f"{path}: the file kept changing while it was being opened; is another program "
            f"replacing it? Pass a different --store."
        )

    @classmethod
    def _replace_blank(cls, path: Path, blank_fd: int | None, meta: SearchMeta) -> Store:
        """Swap the blank file whose lock we hold for a new store, locked before it appears."""
        try:
            temp, lock_fd = _initialised_copy(path, meta)
            try:
                os.replace(temp, path)
            except BaseException:
                temp.unlink(missing_ok=True)
                if lock_fd is not None:
                    os.close(lock_fd)
                raise
        finally:
            if blank_fd is not None:
                os.close(blank_fd)
        _fsync_dir(path.parent)
        return cls._connect(path, write=True, lock_fd=lock_fd)

    def close(self) -> None:
        self._conn.close()
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- meta ---------------------------------------------------------------------------

    def _meta_value(self, key: str) -> Any:
        row = self._conn.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        if row is None:
            return None
        try:
            return json.loads(row[0])
        except (TypeError, ValueError, RecursionError):
            raise self._damaged_meta(f"key {key!r} holds {_show(row[0])}, not JSON") from None

    @property
    def meta(self) -> SearchMeta:
        rows = {
            key: value
            for key, value in self._rows("SELECT key, value FROM meta")
            if isinstance(key, str)
        }
        try:
            meta = SearchMeta.from_rows(rows)
            meta.terrain_evaluators()  # a multi-terrain config must list its terrains properly
        except ValueError as err:
            raise self._damaged_meta(str(err)) from None
        return meta

    def _damaged_meta(self, problem: str) -> StoreError:
        return StoreError(
            f"{self.path}: the store's meta table is damaged: {problem}. The meta table says "
            f"which search the store holds; restore the file from a copy, or start a new "
            f"search with a different --store."
        )

    # -- evaluations --------------------------------------------------------------------

    def add_evaluation(
        self, rec: EvaluationRecord, terrains: tuple[TerrainResult, ...] = ()
    ) -> None:
        """Insert and commit one finished evaluation (idempotent on ``eval_index``) with its
        per-terrain results, in one transaction.

        Without ``terrains``, a one-terrain search's evaluation is stored as its terrain's
        result as well (the evaluation *is* that result); a multi-terrain search passes its
        parts (an evaluation reused from an earlier one has none: the earlier one's rows are
        the same results).
        """
        if not terrains and rec.fidelity == "full":  # a screening score is no terrain result
            key = self._single_terrain_key()
            if key is not None:
                terrains = (
                    TerrainResult(
                        design_hash=rec.design_hash,
                        terrain=self.meta.terrain,
                        evaluator=key,
                        eval_seed=rec.eval_seed,
                        reward=rec.reward,
                        reason=rec.reason,
                        eval_index=rec.eval_index,
                        wall_time=rec.wall_time,
                        worker=rec.worker,
                        finished_at=rec.finished_at,
                    ),
                )
        values = (
            rec.eval_index,
            rec.iteration,
            rec.design_hash,
            json.dumps(list(rec.rule_names)),
            json.dumps(list(rec.rule_indices)),
            rec.reward,
            rec.reason,
            rec.eval_seed,
            rec.wall_time,
            rec.worker,
            rec.finished_at,
            rec.reused_from,
            json.dumps(rec.info, sort_keys=True, default=float),
            rec.fidelity,
            rec.screen_reward,
            rec.stopped_at,
        )
        with self._transaction():
            self._conn.execute(
                f"INSERT OR IGNORE INTO evaluations ({_EVAL_COLUMNS}) "
                f"VALUES ({', '.join('?' * 16)})",
                values,
            )
            for part in terrains:
                self._insert_terrain(part)

    def iter_evaluations(self, *, start: int = 0) -> Iterator[EvaluationRecord]:
        """Evaluations with ``eval_index >= start`` in index order (lazily)."""
        for row in self._rows(
            f"SELECT {self._eval_select} FROM evaluations WHERE eval_index >= ? "
            "ORDER BY eval_index",
            (start,),
        ):
            yield _record(self.path, row)

    def count_evaluations(self) -> int:
        return self._one("SELECT COUNT(*) FROM evaluations")[0]

    def find_cached(self, design_hash: str, eval_seed: int) -> EvaluationRecord | None:
        """An earlier evaluation of the same design with the same seed (this store's terrain
        and evaluator config are fixed), if any."""
        row = self._one(
            f"SELECT {self._eval_select} FROM evaluations WHERE design_hash = ? AND eval_seed = ? "
            "ORDER BY eval_index LIMIT 1",
            (design_hash, eval_seed),
        )
        return None if row is None else _record(self.path, row)

    # -- per-terrain results ------------------------------------------------------------

    def _single_terrain_key(self) -> str | None:
        """The evaluator key of a one-terrain search (``None`` for a multi-terrain one)."""
        if self._own_key is None:
            meta = self.meta
            single = meta.combine is None
            self._own_key = (evaluator_key(meta.terrain_evaluators()[0][1]) if single else None,)
        return self._own_key[0]

    def register_evaluator(self, terrain: str, identity: dict[str, Any]) -> str:
        """Record that this store holds results of ``identity`` under the label ``terrain``
        and return its key (idempotent). StoreError if the label already names another
        evaluator (the same terrain name with other settings, or an edited terrain file)."""
        key = evaluator_key(identity)
        with self._transaction():
            _register(self._conn, self.path, terrain, identity)
        return key

    def evaluators(self) -> list[tuple[str, str, dict[str, Any]]]:
        """``[(terrain label, key, identity)]`` in the order they were added (the search's own
        terrains first)."""
        out = []
        for key, terrain, identity in self._rows(
            "SELECT key, terrain, identity FROM evaluators ORDER BY rowid"
        ):
            try:
                ident = _json_object(identity, "identity")
                out.append((_text(terrain, "terrain"), _text(key, "key"), ident))
            except _Bad as err:
                raise _damaged_row(self.path, "evaluators", "key", key, err) from None
        return out

    def add_terrain_result(self, result: TerrainResult) -> None:
        """Insert and commit one result (idempotent: the first one of a design, evaluator and
        seed stays). Its evaluator must be registered."""
        with self._transaction():
            self._insert_terrain(result)

    def _insert_terrain(self, r: TerrainResult) -> None:
        self._conn.execute(
            f"INSERT OR IGNORE INTO terrain_results ({_TERRAIN_COLUMNS}) "
            f"VALUES ({', '.join('?' * 9)})",
            (
                r.design_hash,
                r.evaluator,
                r.eval_seed,
                r.reward,
                r.reason,
                r.eval_index,
                r.wall_time,
                r.worker,
                r.finished_at,
            ),
        )

    def iter_terrain_results(self) -> Iterator[TerrainResult]:
        """Every per-terrain result, by evaluator (in :meth:`evaluators` order), then by the
        evaluation it was made for (those added later last, in the order they were added)."""
        for row in self._rows(
            _TERRAIN_SELECT + " ORDER BY e.rowid, t.eval_index IS NULL, t.eval_index, t.rowid"
        ):
            yield _terrain_record(self.path, row)

    def find_terrain_result(
        self, design_hash: str, evaluator: str, eval_seed: int
    ) -> TerrainResult | None:
        """The stored result of a design on one evaluator with one seed, if any."""
        row = self._one(
            _TERRAIN_SELECT + " WHERE t.design_hash = ? AND t.evaluator = ? AND t.eval_seed = ?",
            (design_hash, evaluator, eval_seed),
        )
        return None if row is None else _terrain_record(self.path, row)

    def _migrate(self, version: int, meta: SearchMeta, *, temporary: bool) -> None:
        """Bring a schema 1 or 2 store to schema 3 (module docstring). In place, in one
        transaction (a kill leaves the old schema), when writing; when reading, in temporary
        tables that only this connection sees, and a SELECT that fills the new columns."""
        (terrain, identity), *_ = meta.terrain_evaluators()
        key = evaluator_key(identity)
        fill = (
            f"INSERT OR IGNORE INTO {{db}}terrain_results ({_TERRAIN_COLUMNS}) "
            f"SELECT design_hash, ?, eval_seed, reward, reason, eval_index, wall_time, worker, "
            f"finished_at FROM main.evaluations ORDER BY eval_index"
        )
        if temporary:
            if version == 1:
                schema = _TERRAIN_SCHEMA.format(temp="TEMP ")
                for statement in filter(str.strip, schema.split(";")):
                    self._conn.execute(statement)
                _register(self._conn, self.path, terrain, identity, db="temp.")
                self._conn.execute(fill.format(db="temp."), (key,))
            self._eval_select = _OLD_EVAL_SELECT
            return
        with self._transaction():
            if version == 1:
                for statement in filter(str.strip, _TERRAIN_SCHEMA.format(temp="").split(";")):
                    self._conn.execute(statement)
                _register(self._conn, self.path, terrain, identity)
                self._conn.execute(fill.format(db="main."), (key,))
            have = {r[1] for r in self._conn.execute("PRAGMA table_info(evaluations)")}
            for column, kind in _FIDELITY_DDL.items():
                if column not in have:  # a store may have some (written, then rolled back)
                    self._conn.execute(f"ALTER TABLE evaluations ADD COLUMN {column} {kind}")
            self._conn.execute(
                "UPDATE meta SET value = ? WHERE key = 'schema_version'",
                (json.dumps(SCHEMA_VERSION),),
            )

    # -- checkpoints and training -------------------------------------------------------

    def save_checkpoint(self, ckpt: Checkpoint) -> None:
        """Commit ``ckpt``, keeping only the newest two."""
        with self._transaction():
            self._conn.execute(
                "INSERT OR REPLACE INTO checkpoints VALUES (?, ?, ?, ?, ?)",
                (ckpt.next_index, ckpt.iterations_done, ckpt.backend, ckpt.created, ckpt.state),
            )
            self._conn.execute(
                "DELETE FROM checkpoints WHERE next_index NOT IN "
                "(SELECT next_index FROM checkpoints ORDER BY next_index DESC LIMIT ?)",
                (self._keep_checkpoints,),
            )

    def last_checkpoint(self) -> Checkpoint | None:
        """The newest checkpoint row, its columns checked (the blob is the backend's to check)."""
        row = self._one(
            "SELECT next_index, iterations_done, backend, state, created FROM checkpoints "
            "ORDER BY next_index DESC LIMIT 1"
        )
        if row is None:
            return None
        try:
            state = row[3].encode("utf-8") if isinstance(row[3], str) else row[3]
            if not isinstance(state, bytes):
                raise _Bad(f"column 'state' holds {_show(row[3])}, not a checkpoint")
            return Checkpoint(
                _int(row[0], "next_index"),
                _int(row[1], "iterations_done"),
                _text(row[2], "backend"),
                state,
                _text(row[4], "created"),
            )
        except _Bad as err:
            raise StoreError(
                f"{self.path}: its checkpoint row (next_index {_show(row[0])}) is damaged: "
                f"{err}. The evaluations are intact; delete the checkpoints (sqlite3 "
                f"{self.path} 'DELETE FROM checkpoints') to resume by replaying from the "
                f"first evaluation, or start a new search with a different --store."
            ) from None

    def add_training(self, rec: TrainingRecord) -> None:
        with self._transaction():
            self._conn.execute(
                "INSERT OR REPLACE INTO training VALUES (?, ?, ?, ?)",
                (rec.iteration, rec.loss, rec.prediction_error, rec.epsilon),
            )

    def iter_training(self) -> Iterator[TrainingRecord]:
        for row in self._rows(f"SELECT {_TRAINING_COLUMNS} FROM training ORDER BY iteration"):
            try:
                yield TrainingRecord(
                    _int(row[0], "iteration"),
                    _real(row[1], "loss"),
                    _real(row[2], "prediction_error"),
                    None if row[3] is None else _real(row[3], "epsilon"),
                )
            except _Bad as err:
                raise _damaged_row(self.path, "training", "iteration", row[0], err) from None

    # -- plumbing -----------------------------------------------------------------------

    def _rows(self, sql: str, params: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
        """The rows of a query, SQLite's errors (a corrupt page met mid-read) as StoreError."""
        try:
            # not `yield from`: closing this generator late (after the store) must not close
            # the cursor of a closed connection
            for row in self._conn.execute(sql, params):  # noqa: UP028
                yield row
        except _READ_ERRORS as err:
            raise _wrap(self.path, err) from err

    def _one(self, sql: str, params: tuple[Any, ...] = ()) -> tuple[Any, ...] | None:
        """The first row of a query (or None), errors as in :meth:`_rows`."""
        try:
            return self._conn.execute(sql, params).fetchone()
        except _READ_ERRORS as err:
            raise _wrap(self.path, err) from err

    def _transaction(self) -> _Transaction:
        return _Transaction(self._conn, self.path)


class _Transaction:
    """``BEGIN IMMEDIATE`` ... ``COMMIT`` (rollback on error), mapping SQLite errors."""

    def __init__(self, conn: sqlite3.Connection, path: Path) -> None:
        self.conn, self.path = conn, path

    def __enter__(self) -> None:
        try:
            self.conn.execute("BEGIN IMMEDIATE")
        except sqlite3.DatabaseError as err:
            raise _wrap(self.path, err) from err

    def __exit__(self, exc_type: type | None, exc: BaseException | None, tb: object) -> None:
        try:
            if exc_type is None:
                self.conn.execute("COMMIT")
            else:
                self.conn.execute("ROLLBACK")
        except sqlite3.DatabaseError as err:
            raise _wrap(self.path, err) from err
        if isinstance(exc, _READ_ERRORS):  # a statement of the transaction failed
            raise _wrap(self.path, exc) from exc


def _initialised_copy(path: Path, meta: SearchMeta) -> tuple[Path, int | None]:
    """A complete new store beside ``path`` under a temporary name, and a lock on it.

    The lock is taken before the file is linked into place, so the creator holds the store
    from the instant it appears. The connection is closed first, which folds the WAL into the
    main file (no ``-wal`` to carry along; the WAL flag stays in the header).
    """
    try:
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".creating", dir=path.parent)
    except OSError as err:
        raise StoreError(
            f"{path}: cannot create the results store there ({err.strerror or err}). Check "
            f"that the folder exists and is writable, or pass a different --store."
        ) from err
    os.close(fd)
    temp = Path(name)
    try:
        conn = sqlite3.connect(temp, isolation_level=None)
        try:
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=FULL")
            conn.execute("BEGIN IMMEDIATE")
            for statement in filter(str.strip, _SCHEMA.split(";")):
                conn.execute(statement)
            rows = {**meta.to_rows(), "schema_version": json.dumps(SCHEMA_VERSION)}
            conn.executemany("INSERT INTO meta VALUES (?, ?)", rows.items())
            try:
                evaluators = meta.terrain_evaluators()
            except ValueError as err:
                raise StoreError(f"{path}: cannot create the results store: {err}") from None
            for terrain, identity in evaluators:
                _register(conn, path, terrain, identity)
            conn.execute("COMMIT")
        finally:
            conn.close()
        return temp, _lock(temp)
    except sqlite3.DatabaseError as err:
        temp.unlink(missing_ok=True)
        raise _wrap(path, err) from err
    except BaseException:
        temp.unlink(missing_ok=True)
        raise


def _register(
    conn: sqlite3.Connection, path: Path, terrain: str, identity: dict[str, Any], db: str = ""
) -> None:
    """Add the evaluator ``identity`` as ``terrain`` (inside the caller's transaction)."""
    key = evaluator_key(identity)
    row = conn.execute(f"SELECT key FROM {db}evaluators WHERE terrain = ?", (terrain,)).fetchone()
    if row is not None:
        if row[0] != key:
            raise StoreError(
                f"{path}: the store already holds results for terrain {terrain!r} under other "
                f"evaluator settings (its terrain file, profile, --set overrides or actuator "
                f"differ), so new results cannot join them. Use the store's own settings, or "
                f"give the terrain file a new name."
            )
        return
    conn.execute(
        f"INSERT OR IGNORE INTO {db}evaluators (key, terrain, identity) VALUES (?, ?, ?)",
        (key, terrain, json.dumps(identity, sort_keys=True)),
    )


def _terrain_record(path: Path, row: tuple[Any, ...]) -> TerrainResult:
    """A terrain_results row (after its rowid and evaluator label), every column checked."""
    try:
        return TerrainResult(
            design_hash=_text(row[2], "design_hash"),
            terrain=_text(row[1], "terrain"),
            evaluator=_text(row[3], "evaluator"),
            eval_seed=_int(row[4], "eval_seed"),
            reward=None if row[5] is None else _real(row[5], "reward"),
            reason=_text(row[6], "reason"),
            eval_index=None if row[7] is None else _int(row[7], "eval_index"),
            wall_time=_real(row[8], "wall_time"),
            worker=_text(row[9], "worker"),
            finished_at=_text(row[10], "finished_at"),
        )
    except _Bad as err:
        raise _damaged_row(path, "terrain_results", "rowid", row[0], err) from None


def _claim_and_replace(temp: Path, path: Path, link_error: OSError) -> None:
    """Install ``temp`` at ``path`` where hard links are not supported.

    ``path`` is claimed with ``O_CREAT | O_EXCL`` (only one process can), locked, checked to be
    still the claimed file, then replaced. A concurrent :meth:`Store.open_or_create` that sees
    the empty claim cannot replace it: that needs the claim's lock, which we hold.
    """
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_EXCL)
    except FileExistsError as err:
        raise _Exists(f"{path}: already exists; open it to resume, or choose a new name") from err
    except OSError as err:
        raise StoreError(
            f"{path}: cannot create the results store ({err.strerror or link_error}). Check "
            f"that the folder is writable, or pass a different --store."
        ) from err
    try:
        try:
            import fcntl

            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except ImportError:  # pragma: no cover - not POSIX
            pass
        except OSError as err:
            raise _Exists(f"{path}: another process is creating this results store") from err
        if not _is_current(fd, path):
            raise _Exists(f"{path}: another process is creating this results store")
        os.replace(temp, path)
    finally:
        os.close(fd)


def _is_blank(path: Path) -> bool:
    """True for an empty file or an SQLite database without a single table."""
    if path.stat().st_size == 0:
        return True
    try:
        conn = sqlite3.connect(f"{path.absolute().as_uri()}?mode=ro", uri=True)
        try:
            return conn.execute("SELECT COUNT(*) FROM sqlite_master").fetchone()[0] == 0
        finally:
            conn.close()
    except _READ_ERRORS:
        return False


class _Bad(ValueError):
    """One column of a row holds what the store never writes (the message says which)."""


def _record(path: Path, row: tuple[Any, ...]) -> EvaluationRecord:
    """An evaluation row, every column checked: a store may come from anyone."""
    try:
        return EvaluationRecord(
            eval_index=_int(row[0], "eval_index"),
            iteration=_int(row[1], "iteration"),
            design_hash=_text(row[2], "design_hash"),
            rule_names=tuple(_json_list(row[3], "rule_names", str, "strings")),
            rule_indices=tuple(_json_list(row[4], "rule_indices", int, "rule indices")),
            reward=None if row[5] is None else _real(row[5], "reward"),
            reason=_text(row[6], "reason"),
            eval_seed=_int(row[7], "eval_seed"),
            wall_time=_real(row[8], "wall_time"),
            worker=_text(row[9], "worker"),
            finished_at=_text(row[10], "finished_at"),
            reused_from=None if row[11] is None else _int(row[11], "reused_from"),
            info=_json_object(row[12], "info"),
            fidelity=_fidelity(row[13]),
            screen_reward=None if row[14] is None else _real(row[14], "screen_reward"),
            stopped_at=None if row[15] is None else _int(row[15], "stopped_at"),
        )
    except _Bad as err:
        raise _damaged_row(path, "evaluations", "eval_index", row[0], err) from None


def _fidelity(value: Any) -> str:
    if value not in FIDELITIES:
        raise _Bad(f"column 'fidelity' holds {_show(value)}, not one of {', '.join(FIDELITIES)}")
    return value


def _damaged_row(path: Path, table: str, key: str, value: Any, err: _Bad) -> StoreError:
    where = f"{key} = {value}" if _is_int(value) else f"{key} {_show(value)}"
    fix = (
        f"delete that row (sqlite3 {path} 'DELETE FROM {table} WHERE {key} = {value}')"
        if _is_int(value)
        else "delete that row"
    )
    return StoreError(
        f"{path}: row {where} of table {table!r} is damaged: {err}. Restore the file from a "
        f"copy, or {fix}."
    )


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _int(value: Any, column: str) -> int:
    if not _is_int(value):
        raise _Bad(f"column {column!r} holds {_show(value)}, not an integer")
    return value


def _real(value: Any, column: str) -> float:
    if not isinstance(value, int | float) or isinstance(value, bool):
        raise _Bad(f"column {column!r} holds {_show(value)}, not a number")
    return float(value)


def _text(value: Any, column: str) -> str:
    if not isinstance(value, str):
        raise _Bad(f"column {column!r} holds {_show(value)}, not text")
    return value


def _json(value: Any, column: str) -> Any:
    try:
        return json.loads(_text(value, column))
    except (ValueError, RecursionError) as err:
        if isinstance(err, _Bad):
            raise
        raise _Bad(f"column {column!r} is not valid JSON ({str(err)[:120]})") from None


def _json_list(value: Any, column: str, kind: type, what: str) -> list[Any]:
    items = _json(value, column)
    if not isinstance(items, list) or not all(
        isinstance(x, kind) and not isinstance(x, bool) and (kind is not int or x >= 0)
        for x in items
    ):
        raise _Bad(f"column {column!r} holds {_show(value)}, not a JSON list of {what}")
    return items


def _json_object(value: Any, column: str) -> dict[str, Any]:
    obj = _json(value, column)
    if not isinstance(obj, dict):
        raise _Bad(f"column {column!r} holds {_show(value)}, not a JSON object")
    return obj


def _show(value: Any) -> str:
    """A stored value as a message shows it (short, and never a Python repr of a blob)."""
    if value is None:
        return "NULL"
    if isinstance(value, bytes):
        return f"a blob of {len(value)} bytes"
    if isinstance(value, str):
        text = value if len(value) <= 40 else value[:37] + "..."
        return f"the text {json.dumps(text)}"
    return f"the number {value}"


def _wrap(path: Path, err: sqlite3.DatabaseError | UnicodeDecodeError) -> StoreError:
    text = " ".join(str(err).split())  # SQLite's text may quote damaged bytes, newlines too
    if isinstance(err, UnicodeDecodeError) or "decode to UTF-8" in text:
        column = re.search(r"column '(\w+)'", text)
        where = f" (in column {column.group(1)!r})" if column else ""
        return StoreError(
            f"{path}: not a readable results store: it holds text that is not UTF-8{where}, "
            f"so the file is damaged. Restore it from a copy, or start a new search with a "
            f"different --store."
        )
    if "locked" in text or "busy" in text:
        return StoreError(f"{path}: the results store is locked by another process ({text})")
    if "not a database" in text or "malformed" in text or "corrupt" in text:
        return StoreError(
            f"{path}: not a readable results store: the file is corrupt or not SQLite ({text}). "
            f"Restore it from a copy, or start a new search with a different --store."
        )
    return StoreError(f"{path}: results store error: {text}")
