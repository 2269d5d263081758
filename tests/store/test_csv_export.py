"""``rgc results --csv``: what produced each result, and every terrain's reward, in the CSV."""

from __future__ import annotations

import csv
import io
from dataclasses import replace
from pathlib import Path

from test_fidelity import _full, _screened
from test_terrain_results import FLAT, RIDGED, _meta, _multi_meta, _part, _rec

from rgdsl.lang import load_grammar
from rgdsl.store import Store
from rgdsl.store.csv_io import export_csv, import_csv


def _exported(store: Store) -> list[dict[str, str]]:
    out = io.StringIO()
    export_csv(store, out)
    return list(csv.DictReader(io.StringIO(out.getvalue())))


def test_a_screened_out_design_is_exported_with_its_fidelity_and_screening_score(
    tmp_path: Path,
) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_screened(0, "h0", 4.003, stopped=16))
        store.add_evaluation(_full(1, "h1", 5.2, screen=4.4))
        rows = _exported(store)
    assert [(r["result"], r["fidelity"], r["screen_reward"], r["stopped_at"]) for r in rows] == [
        ("None", "screen", "4.003", "16"),
        ("5.2", "full", "4.4", ""),
    ]


def test_an_unscreened_store_exports_full_fidelity_and_no_terrain_columns(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _meta()) as store:
        store.add_evaluation(_rec(0, "h0", 4.5))
        rows = _exported(store)
    assert [(r["fidelity"], r["screen_reward"]) for r in rows] == [("full", "")]
    assert not [c for c in rows[0] if c.startswith("reward[")]


def test_a_multi_terrain_store_exports_each_terrains_reward(tmp_path: Path) -> None:
    with Store.create(tmp_path / "r.sqlite", _multi_meta()) as store:
        parts = (_part("h0", FLAT, "flat", 5.0, 0), _part("h0", RIDGED, "ridged", None, 0))
        store.add_evaluation(_rec(0, "h0", None), parts)
        store.add_evaluation(_rec(1, "h1", 4.5, seed=8))  # no per-terrain rows for seed 8
        rows = _exported(store)
    assert [(r["reward[flat]"], r["reward[ridged]"]) for r in rows] == [("5.0", "None"), ("", "")]


def _store_with_replayable_rows(path: Path) -> Path:
    """Rows whose rule sequence the standard grammar replays (import re-derives each)."""
    rules = {"rule_indices": (0, 1, 2)}
    with Store.create(path, _meta()) as store:
        store.add_evaluation(replace(_screened(0, "h0", 4.003, stopped=16), **rules))
        store.add_evaluation(replace(_full(1, "h1", 5.2, screen=4.4), **rules))
    return path


def test_the_fidelity_columns_survive_an_export_and_import(tmp_path: Path) -> None:
    log = tmp_path / "log.csv"
    with Store.open(_store_with_replayable_rows(tmp_path / "a.sqlite")) as store:
        with log.open("w", newline="") as handle:
            export_csv(store, handle)
    with Store.create(tmp_path / "b.sqlite", _meta()) as store:
        report = import_csv([log], load_grammar("standard"), store)
        rows = [
            (r.fidelity, r.reward, r.screen_reward, r.stopped_at) for r in store.iter_evaluations()
        ]
    assert report.problems == ()
    assert rows == [("screen", None, 4.003, 16), ("full", 5.2, 4.4, None)]


def test_an_imported_row_with_an_unknown_fidelity_is_reported_not_stored(tmp_path: Path) -> None:
    log = tmp_path / "log.csv"
    log.write_text('iteration,rule_seq,opt_seed,result,fidelity\n0,"[0, 1, 2]",7,4.5,approximate\n')
    with Store.create(tmp_path / "b.sqlite", _meta()) as store:
        report = import_csv([log], load_grammar("standard"), store)
        assert store.count_evaluations() == 0
    assert report.imported == 0
    assert report.problems == (f"{log}:2: fidelity 'approximate' is not one of full, screen",)
