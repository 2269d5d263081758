"""How a store's designs rank (``rgdsl.app.ranking``), one rule each."""

from __future__ import annotations

from pathlib import Path

import pytest

from rgdsl.app.ranking import RankedDesign, rank, safe_name, write_design
from rgdsl.derive.designfile import load_design
from rgdsl.diag import StoreError
from rgdsl.lang import load_grammar
from rgdsl.store import EvaluationRecord


def _row(index: int, design: str, reward: float | None) -> EvaluationRecord:
    return EvaluationRecord(
        eval_index=index,
        iteration=index,
        design_hash=design,
        rule_names=(),
        rule_indices=(),
        reward=reward,
        reason="" if reward is not None else "self-collision",
        eval_seed=index,
    )


def _order(places: list[RankedDesign]) -> list[tuple[int, str, float | None]]:
    return [(p.rank, p.record.design_hash, p.record.reward) for p in places]


def test_a_design_evaluated_twice_ranks_once_with_its_best_reward() -> None:
    rows = [_row(0, "a", 4.1), _row(1, "b", 4.5), _row(2, "a", 4.9)]
    assert _order(rank(rows)) == [(1, "a", 4.9), (2, "b", 4.5)]


def test_an_invalid_evaluation_never_ranks() -> None:
    assert _order(rank([_row(0, "a", None), _row(1, "b", 4.0)])) == [(1, "b", 4.0)]


def test_a_tie_goes_to_the_earlier_evaluation() -> None:
    places = rank([_row(3, "late", 5.0), _row(1, "early", 5.0)])
    assert [p.record.design_hash for p in places] == ["early", "late"]


def test_top_keeps_only_the_best() -> None:
    rows = [_row(i, f"d{i}", float(i)) for i in range(5)]
    assert [p.record.design_hash for p in rank(rows, top=2)] == ["d4", "d3"]


@pytest.mark.parametrize(
    ("stored", "name"),
    [("../../etc/passwd", "etc_pa"), ("ab.cd/ef", "ab_cd_ef"), ("///", "design")],
)
def test_a_stored_hash_becomes_a_file_name_that_stays_in_its_folder(stored: str, name: str) -> None:
    assert safe_name(stored) == name


def test_a_ranked_design_is_written_as_its_replayed_design_file(tmp_path: Path) -> None:
    grammar = load_grammar("standard")
    record = _row(0, "a", 5.0)
    indices = (0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8)
    record = EvaluationRecord(**{**record.__dict__, "rule_indices": indices})
    path = tmp_path / "best.json"
    write_design(path, grammar, RankedDesign(1, record), where="run.sqlite")
    assert load_design(path, grammar).derivation.rule_indices(grammar) == list(indices)


def test_a_design_that_does_not_replay_is_a_store_error_naming_the_store(tmp_path: Path) -> None:
    record = EvaluationRecord(**{**_row(7, "a", 5.0).__dict__, "rule_indices": (999,)})
    with pytest.raises(StoreError, match=r"run\.sqlite: evaluation 7 \(rank 1\) does not replay"):
        write_design(tmp_path / "x.json", load_grammar("standard"), RankedDesign(1, record),
                     where="run.sqlite")  # fmt: skip
