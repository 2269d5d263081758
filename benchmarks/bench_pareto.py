"""Pareto front speed: 20,000 points (the paper's §9.2 run) in 2, 3 and 4 objectives.

Run: ``.venv/bin/python benchmarks/bench_pareto.py [-n 20000] [--repeat 5] [--worst]``. Prints,
per shape of data, the front size and the best and median time of
:func:`rgdsl.pareto.pareto_front` over the repeats. The shapes:

- ``uniform``: independent rewards (a small front, the common case);
- ``correlated``: rewards that rise together, like one design good on every terrain;
- ``rounded``: normal rewards rounded to 0.01 (many ties and exact duplicates);
- ``sphere``: points on the positive unit sphere, every one on the front (the worst case; in
  four objectives it takes seconds, so it runs only with ``--worst``);
- ``masked``: uniform with a third of the rows invalid.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from rgdsl.pareto import pareto_front


def shapes(n: int, k: int, rng: np.random.Generator) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    ones = np.ones(n, dtype=bool)
    uniform = rng.random((n, k))
    base = rng.normal(size=(n, 1))
    correlated = base + 0.3 * rng.normal(size=(n, k))
    rounded = np.round(rng.normal(size=(n, k)), 2)
    sphere = np.abs(rng.normal(size=(n, k)))
    sphere /= np.linalg.norm(sphere, axis=1, keepdims=True)
    return {
        "uniform": (uniform, ones),
        "correlated": (correlated, ones),
        "rounded": (rounded, ones),
        "sphere": (sphere, ones),
        "masked": (uniform, rng.random(n) > 1 / 3),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-n", type=int, default=20_000, help="points")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--worst", action="store_true", help="also 4 objectives on a sphere")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    print(f"{args.n} points, best / median of {args.repeat} runs")
    print(f"{'objectives':>10} {'data':<11} {'front':>7} {'best ms':>9} {'median ms':>10}")
    for k in (2, 3, 4):
        for name, (points, valid) in shapes(args.n, k, rng).items():
            if k > 3 and name == "sphere" and not args.worst:
                continue
            times = []
            for _ in range(args.repeat):
                start = time.perf_counter()
                front = pareto_front(points, valid)
                times.append(time.perf_counter() - start)
            print(
                f"{k:>10} {name:<11} {len(front):>7} {min(times) * 1e3:>9.1f} "
                f"{statistics.median(times) * 1e3:>10.1f}"
            )


if __name__ == "__main__":
    main()
