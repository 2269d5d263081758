"""The best reward so far along a search: the curve ``rgc plot`` and ``rgc report`` draw.

One definition, so the two pictures of one store can never disagree (they had two copies).
Invalid evaluations (no reward) add no point: the curve starts at the first valid result.

>>> running_best([(0, 4.0), (1, None), (2, 3.5), (3, 4.2)])
([0, 2, 3], [4.0, 4.0, 4.2])
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["running_best"]


def running_best(points: Iterable[tuple[int, float | None]]) -> tuple[list[int], list[float]]:
    """``(xs, best so far)``, one point per valid ``(x, reward)`` in the order given."""
    xs: list[int] = []
    ys: list[float] = []
    best: float | None = None
    for x, reward in points:
        if reward is None:
            continue
        best = reward if best is None else max(best, reward)
        xs.append(x)
        ys.append(best)
    return xs, ys
