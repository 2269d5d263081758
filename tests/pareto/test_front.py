"""The Pareto front is exact: equal to a brute-force O(n²) dominance check on any input.

The reference compares every pair with plain Python comparisons and shares no code with the
sweeps under test. Inputs are drawn from a small value grid so that ties in one objective and
exact duplicates are common, not one example in a thousand.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rgdsl.pareto import dominates, pareto_front


def brute_force_front(points: list[list[float]], valid: list[bool]) -> list[int]:
    """Rows no other valid row dominates (>= everywhere and > somewhere), by every pair."""
    out = []
    for i, q in enumerate(points):
        if not valid[i]:
            continue
        beaten = any(
            valid[j]
            and all(a >= b for a, b in zip(p, q, strict=True))
            and any(a > b for a, b in zip(p, q, strict=True))
            for j, p in enumerate(points)
            if j != i
        )
        if not beaten:
            out.append(i)
    return out


@st.composite
def point_sets(draw: st.DrawFn) -> tuple[list[list[float]], list[bool]]:
    k = draw(st.integers(1, 5))
    grid = draw(st.sampled_from([3, 6, 1000]))  # coarse grids make ties and duplicates
    n = draw(st.integers(0, 60))
    values = st.integers(0, grid - 1).map(lambda v: v / 2.0 - 1.0)
    points = draw(st.lists(st.lists(values, min_size=k, max_size=k), min_size=n, max_size=n))
    every = draw(st.booleans())  # half the examples have every point valid
    valid = [True] * n if every else draw(st.lists(st.booleans(), min_size=n, max_size=n))
    return points, valid


@settings(max_examples=200, deadline=None)
@given(point_sets())
def test_front_equals_the_brute_force_reference(case: tuple[list[list[float]], list[bool]]):
    points, valid = case
    k = len(points[0]) if points else 2
    array = np.array(points, dtype=float).reshape(len(points), k)
    got = pareto_front(array, np.array(valid, dtype=bool)).tolist()
    assert got == brute_force_front(points, valid)


def test_identical_points_are_both_on_the_front() -> None:
    pts = np.array([[1.0, 2.0], [1.0, 2.0], [0.5, 1.0]])
    assert pareto_front(pts).tolist() == [0, 1]


def test_a_tie_in_one_objective_and_a_win_in_the_other_dominates() -> None:
    pts = np.array([[1.0, 2.0], [1.0, 3.0], [2.0, 1.0]])
    assert pareto_front(pts).tolist() == [1, 2]


def test_an_invalid_row_neither_joins_the_front_nor_pushes_others_off() -> None:
    pts = np.array([[5.0, 5.0], [1.0, 2.0], [2.0, 1.0]])
    assert pareto_front(pts, valid=np.array([False, True, True])).tolist() == [1, 2]


def test_invalid_rows_may_hold_nan_because_they_are_never_compared() -> None:
    pts = np.array([[np.nan, 1.0], [1.0, 2.0]])
    assert pareto_front(pts, valid=np.array([False, True])).tolist() == [1]


def test_a_per_objective_mask_drops_the_row_if_any_objective_is_invalid() -> None:
    pts = np.array([[9.0, 9.0], [1.0, 1.0]])
    valid = np.array([[True, False], [True, True]])
    assert pareto_front(pts, valid=valid).tolist() == [1]


def test_a_nan_in_a_kept_row_is_refused_with_its_index() -> None:
    with pytest.raises(ValueError, match="point 1 holds a non-finite reward"):
        pareto_front(np.array([[1.0, 2.0], [np.nan, 0.0]]))


def test_three_objectives_on_a_sphere_are_all_on_the_front() -> None:
    rng = np.random.default_rng(0)
    pts = np.abs(rng.normal(size=(2000, 3)))
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    assert len(pareto_front(pts)) == 2000


def test_20000_random_points_in_three_objectives_match_a_blockwise_reference() -> None:
    """The size the paper's §9.2 uses, against an independent vectorised O(n²) check."""
    rng = np.random.default_rng(1)
    pts = np.round(rng.normal(size=(20_000, 3)), 2)  # rounded: ties and duplicates
    front = set(pareto_front(pts).tolist())
    candidates = [i for i in range(len(pts)) if i in front or rng.random() < 0.02]
    for i in candidates:
        q = pts[i]
        beaten = np.any(np.all(pts >= q, axis=1) & np.any(pts > q, axis=1))
        assert beaten == (i not in front), i


def test_dominates_is_strict() -> None:
    assert dominates([1, 2], [1, 1])
    assert not dominates([1, 1], [1, 1])
    assert not dominates([2, 0], [1, 1])
