"""A store's designs against its terrains, their fronts, and the plot of them."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from rgdsl.diag import StoreError
from rgdsl.pareto.plot import plot_fronts, thumbnail_picks
from rgdsl.pareto.table import front_numbers, terrain_table
from rgdsl.store import EvaluationRecord, SearchMeta, Store, TerrainResult, evaluator_key

IDS = {t: {"profile": "quick", "terrain": t} for t in ("flat", "ridged", "wall")}


def _store(path: Path, rows: list[tuple[str, dict[str, float | None]]]) -> Path:
    """A three-terrain store: evaluation i of design rows[i][0] with its per-terrain rewards."""
    meta = SearchMeta(
        grammar_name="standard",
        grammar_hash="abc",
        grammar_text="",
        terrain="flat,ridged,wall",
        evaluator_config={
            "combine": "mean",
            "terrains": [{"terrain": t, "identity": IDS[t]} for t in IDS],
        },
        search_config={},
        backend="random",
        seed=0,
    )
    with Store.create(path, meta) as store:
        for i, (design, rewards) in enumerate(rows):
            parts = tuple(
                TerrainResult(
                    design, t, evaluator_key(IDS[t]), i, r, "" if r is not None else "unstable", i
                )
                for t, r in rewards.items()
            )
            rec = EvaluationRecord(i, i, design, (f"rule_{design}",), (i,), None, "", i)
            store.add_evaluation(rec, parts)
    return path


ROWS = [
    ("a", {"flat": 5.0, "ridged": 4.0, "wall": 4.5}),
    ("b", {"flat": 4.0, "ridged": 5.0, "wall": 4.5}),
    ("c", {"flat": 4.5, "ridged": 4.5, "wall": 4.0}),
    ("d", {"flat": 3.0, "ridged": 3.0, "wall": 6.0}),
    ("e", {"flat": 9.0, "ridged": None, "wall": 3.0}),  # invalid on ridged
    ("a", {"flat": 5.5, "ridged": 3.0, "wall": 4.5}),  # a again, better on flat
]


def test_a_design_counts_once_with_its_best_reward_on_each_terrain(tmp_path: Path) -> None:
    with Store.open(_store(tmp_path / "r.sqlite", ROWS)) as store:
        table = terrain_table(store)
    assert table.terrains == ("flat", "ridged", "wall")
    assert [d.design_hash for d in table.designs] == ["a", "b", "c", "d", "e"]
    assert table.rewards[0].tolist() == [5.5, 4.0, 4.5]
    assert not table.valid[4, 1] and table.reasons[4] == ("", "unstable", "")


def test_every_pair_and_all_terrains_get_a_front(tmp_path: Path) -> None:
    with Store.open(_store(tmp_path / "r.sqlite", ROWS)) as store:
        table = terrain_table(store)
    fronts = {group: table.designs_of(front) for group, front in table.fronts().items()}
    assert fronts == {
        ("flat", "ridged"): ["a", "b", "c"],
        ("flat", "wall"): ["a", "d", "e"],
        ("ridged", "wall"): ["b", "d"],  # b beats a on ridged and ties it on wall
        ("flat", "ridged", "wall"): ["a", "b", "c", "d"],
    }


def test_a_design_invalid_on_a_terrain_is_left_out_of_its_fronts_only(tmp_path: Path) -> None:
    with Store.open(_store(tmp_path / "r.sqlite", ROWS)) as store:
        table = terrain_table(store)
    assert "e" not in table.designs_of(table.front(("flat", "ridged")))
    assert "e" in table.designs_of(table.front(("flat", "wall")))  # best on flat, valid there


def test_a_terrain_without_results_is_reported_with_eval_store(tmp_path: Path) -> None:
    with (
        Store.open(_store(tmp_path / "r.sqlite", ROWS)) as store,
        pytest.raises(StoreError, match=r"no results for terrain\(s\) 'gap'.*rgc eval-store"),
    ):
        terrain_table(store, ("flat", "gap"))


def test_a_design_not_yet_evaluated_on_a_terrain_says_so(tmp_path: Path) -> None:
    path = _store(tmp_path / "r.sqlite", ROWS[:2])
    with Store.open(path, write=True) as store:
        key = store.register_evaluator("gap", {"terrain": "gap"})
        store.add_terrain_result(TerrainResult("a", "gap", key, 0, 4.2))
        table = terrain_table(store, ("flat", "gap"))
    assert table.reasons[1] == ("", "not evaluated")
    assert table.designs_of(table.front(("flat", "gap"))) == ["a"]


def test_front_numbers_follow_first_appearance() -> None:
    assert front_numbers([np.array([3, 1]), np.array([1, 0])]) == {3: 1, 1: 2, 0: 3}


def test_thumbnails_spread_along_a_long_front_with_both_ends() -> None:
    front = np.arange(10)
    xs = np.arange(10.0)[::-1]  # design 9 has the smallest first reward
    picks = thumbnail_picks(front, xs, 4)
    assert len(picks) == 4 and picks[0] == 9 and picks[-1] == 0


def test_the_plot_has_a_panel_per_pair_and_returns_the_fronts_drawn(tmp_path: Path) -> None:
    import imageio.v3 as iio

    with Store.open(_store(tmp_path / "r.sqlite", ROWS)) as store:
        table = terrain_table(store)
    asked: list[tuple[int, ...]] = []

    def fake(grammar: object, rules: tuple[int, ...]) -> np.ndarray:
        asked.append(tuple(rules))
        return np.full((30, 40, 3), 200, dtype=np.uint8)

    buffer = io.BytesIO()
    drawn = plot_fronts(table, buffer, grammar=object(), thumbnail=fake, image_format="png")
    assert set(drawn) == {("flat", "ridged"), ("flat", "wall"), ("ridged", "wall")}
    assert sorted(set(asked)) == [(0,), (1,), (2,), (3,), (4,)]  # each front design once
    image = iio.imread(buffer.getvalue())
    assert image.shape[1] > 3 * image.shape[0] / 2  # three panels side by side


def test_a_plot_of_one_terrain_is_refused() -> None:
    with pytest.raises(ValueError, match="at least two terrains"):
        from rgdsl.pareto.table import TerrainTable

        table = TerrainTable(("flat",), (), np.zeros((0, 1)), np.zeros((0, 1), bool), ())
        plot_fronts(table, io.BytesIO(), thumbnails=False, image_format="png")
