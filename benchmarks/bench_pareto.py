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

Then the path ``rgc pareto STORE`` takes on a synthetic store of ``n`` designs × 3 terrains
(one per evaluation, a tenth invalid everywhere): reading it into a table
(:func:`rgdsl.pareto.table.terrain_table`) and computing the fronts of every pair and of all
three.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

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
    bench_store(args.n, rng)


def bench_store(n: int, rng: np.random.Generator) -> None:
    from rgdsl.pareto.table import terrain_table
    from rgdsl.store import EvaluationRecord, SearchMeta, Store, TerrainResult, evaluator_key

    terrains = ("flat", "ridged", "wall")
    idents = {t: {"bench": t} for t in terrains}
    meta = SearchMeta(
        grammar_name="bench",
        grammar_hash="bench",
        grammar_text="",
        terrain=",".join(terrains),
        evaluator_config={
            "combine": "mean",
            "terrains": [{"terrain": t, "identity": idents[t]} for t in terrains],
        },
        search_config={},
        backend="random",
        seed=0,
    )
    rewards = 4.0 + rng.random((n, 3))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bench.sqlite"
        start = time.perf_counter()
        with Store.create(path, meta) as store:
            store._conn.execute("PRAGMA synchronous=OFF")  # the writes are not what is measured
            for i in range(n):
                bad = i % 10 == 0
                parts = tuple(
                    TerrainResult(
                        f"d{i}",
                        t,
                        evaluator_key(idents[t]),
                        i,
                        None if bad else float(rewards[i, j]),
                        "bad" if bad else "",
                        i,
                    )
                    for j, t in enumerate(terrains)
                )
                rec = EvaluationRecord(i, i, f"d{i}", ("a", "b"), (0, 1), None, "", i)
                store.add_evaluation(rec, parts)
        written = time.perf_counter() - start
        with Store.open(path) as store:
            start = time.perf_counter()
            table = terrain_table(store)
            read = time.perf_counter() - start
        start = time.perf_counter()
        fronts = table.fronts()
        fronted = time.perf_counter() - start
    sizes = ", ".join(f"{'+'.join(g)} {len(f)}" for g, f in fronts.items())
    print()
    print(f"store of {n} designs x 3 terrains (written in {written:.1f} s, not measured)")
    print(f"{'read table ms':>14} {'4 fronts ms':>12}  front sizes")
    print(f"{read * 1e3:>14.0f} {fronted * 1e3:>12.1f}  {sizes}")


if __name__ == "__main__":
    main()
