"""Exact Pareto fronts of reward vectors (every objective maximised).

A point ``p`` *dominates* ``q`` when ``p >= q`` in every objective and ``p != q``; the front is
the set of points nothing dominates. So ties are handled exactly: two identical points never
dominate each other (both are on the front, or neither), and a point equal to another in one
objective and better in the other dominates it.

Invalid results are left out by a boolean mask, never by NaN or -inf sentinels: a sentinel
can tie with or beat a real reward, and NaN compares false both ways. Non-finite values in
rows the mask keeps are refused.

The algorithms are the classic sweeps (Kung, Luccio & Preparata 1975) on the distinct points:
after a lexicographic sort in decreasing order, only an earlier point can dominate a later one.

- 2 objectives: a point is on the front iff its second reward beats the running maximum of
  the earlier ones (vectorised, O(n log n)).
- 3 objectives: the earlier points' maxima in the last two objectives form a staircase; one
  binary search per point asks whether any earlier point is at least as good in both
  (O(n log n) searches; 20,000 points in a few tens of milliseconds).
- more: each block of points is checked against the front so far and against itself with
  array comparisons (O(n·|front|)).
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right

import numpy as np

__all__ = ["dominates", "pareto_front"]

#: points per block in the general (4+ objectives) filter
_BLOCK = 256


def dominates(p: np.ndarray, q: np.ndarray) -> bool:
    """Whether reward vector ``p`` dominates ``q`` (at least as good everywhere, not equal)."""
    p, q = np.asarray(p), np.asarray(q)
    return bool(np.all(p >= q) and np.any(p > q))


def pareto_front(points: np.ndarray, valid: np.ndarray | None = None) -> np.ndarray:
    """Indices (ascending) of the rows of ``points`` (n × k) that no other kept row dominates.

    ``valid`` (n booleans, or n × k: a row is kept when all its entries are) leaves rows out
    of the comparison entirely, so an invalid design neither is on the front nor pushes
    anything off it. Duplicates of a front point are all returned.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2:
        raise ValueError(f"points must be an n × k array, not of shape {pts.shape}")
    n, k = pts.shape
    keep = np.ones(n, dtype=bool) if valid is None else np.asarray(valid, dtype=bool)
    if keep.ndim == 2:
        keep = keep.all(axis=1)
    if keep.shape != (n,):
        raise ValueError(f"valid must hold {n} booleans (one per point), not {keep.shape}")
    rows = np.flatnonzero(keep)
    if rows.size == 0 or k == 0:
        return rows
    kept = pts[rows]
    if not np.isfinite(kept).all():
        bad = rows[~np.isfinite(kept).all(axis=1)][0]
        raise ValueError(
            f"point {bad} holds a non-finite reward ({pts[bad].tolist()}); mark invalid "
            f"results with `valid` instead of NaN or infinity"
        )
    order = np.lexsort(kept.T[::-1])[::-1]  # decreasing, first objective most significant
    ordered = kept[order]
    repeat = np.zeros(len(ordered), dtype=bool)
    repeat[1:] = (ordered[1:] == ordered[:-1]).all(axis=1)  # duplicates are now neighbours
    group = np.cumsum(~repeat) - 1  # each sorted row's distinct point
    ranked = ordered[~repeat]
    if k == 1:
        on = ranked[:, 0] == ranked[0, 0]
    elif k == 2:
        on = _front2(ranked)
    elif k == 3:
        on = _front3(ranked)
    else:
        on = _front_general(ranked)
    on_kept = np.empty(len(kept), dtype=bool)
    on_kept[order] = on[group]
    return rows[on_kept]


def _front2(ranked: np.ndarray) -> np.ndarray:
    """Distinct points sorted decreasing: earlier points have x >= this x, and one with equal
    x has greater y, so a point is dominated iff some earlier y is >= its y."""
    y = ranked[:, 1]
    best_before = np.maximum.accumulate(np.concatenate(([-np.inf], y[:-1])))
    return y > best_before


def _front3(ranked: np.ndarray) -> np.ndarray:
    """Every earlier point has x >= this x (and is distinct), so a point is dominated iff an
    earlier one has y' >= y and z' >= z. The staircase holds the earlier points' maxima in
    (y, z): y increasing, z decreasing, so the largest z among y' >= y is at the first y' >= y.
    Dominated points never enter it (whatever dominates them covers them)."""
    ys: list[float] = []
    zs: list[float] = []
    on = np.zeros(len(ranked), dtype=bool)
    for i, (y, z) in enumerate(ranked[:, 1:].tolist()):
        at = bisect_left(ys, y)
        if at < len(ys) and zs[at] >= z:
            continue
        on[i] = True
        # drop the staircase steps (y', z') with y' <= y and z' <= z: the new point covers them
        stop = bisect_right(ys, y)
        start = stop
        while start > 0 and zs[start - 1] <= z:
            start -= 1
        ys[start:stop] = [y]
        zs[start:stop] = [z]
    return on


def _front_general(ranked: np.ndarray) -> np.ndarray:
    """Blocks of sorted distinct points, each checked against the front so far and against
    itself. Checking against front members suffices: whatever dominates a point is dominated
    by, or is, a front member (dominance is transitive), and it comes earlier in the order."""
    on = np.zeros(len(ranked), dtype=bool)
    front = np.empty((0, ranked.shape[1]))
    for start in range(0, len(ranked), _BLOCK):
        block = ranked[start : start + _BLOCK]
        ge = (front[:, None, :] >= block[None, :, :]).all(axis=2)  # distinct: >= all is dominance
        alive = ~ge.any(axis=0)
        cand = block[alive]
        inner = (cand[:, None, :] >= cand[None, :, :]).all(axis=2)
        np.fill_diagonal(inner, False)
        survivors = np.flatnonzero(alive)[~inner.any(axis=0)]
        on[start + survivors] = True
        front = np.concatenate([front, block[survivors]])
    return on
