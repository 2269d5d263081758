"""The original's CSV logs as a new store (``rgdsl.app.log_import``)."""

from __future__ import annotations

from pathlib import Path

from rgdsl.app.log_import import import_logs
from rgdsl.store import Store

SEQ = "[0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]"


def _log(tmp_path: Path) -> Path:
    log = tmp_path / "mcts_flat.csv"
    log.write_text(f'iteration,rule_seq,opt_seed,result\n0,"{SEQ}",7,5.25\n1,"[99]",8,4.0\n')
    return log


def test_an_imported_store_names_its_logs_instead_of_an_evaluator(tmp_path: Path) -> None:
    import_logs([_log(tmp_path)], "standard", tmp_path / "s.sqlite", terrain="flat", algo="mcts")
    with Store.open(tmp_path / "s.sqlite") as store:
        assert store.meta.evaluator_config == {"imported_from": ["mcts_flat.csv"]}
        assert (store.meta.backend, store.meta.grammar_name) == ("mcts", "standard")


def test_rows_that_replay_are_imported_and_the_others_reported(tmp_path: Path) -> None:
    out = tmp_path / "s.sqlite"
    report = import_logs([_log(tmp_path)], "standard", out, terrain="flat", algo="mcts")
    assert report.imported == 1 and len(report.problems) == 1
    assert "mcts_flat.csv" in str(report.problems[0])
    with Store.open(out) as store:
        (row,) = store.iter_evaluations()
    assert row.reward == 5.25 and len(row.rule_indices) == 25
