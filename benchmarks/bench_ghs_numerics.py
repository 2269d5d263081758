"""Benchmark: GHS's learning curves in float32 against float64, on real evaluations.

Issue 14 asks to switch GHS's network to float32 only once its learning curve is shown to be
unchanged. ``bench_ghs_overhead.py`` compares the two on a synthetic reward; this one runs
real searches (``rgdsl.app.search_job``: MuJoCo + MPPI at ``--profile``, ``-j 1``, one MuJoCo
thread) of ``--grammar`` (``legged`` by default: the shipped grammar whose designs walk, so
the rewards the network learns from differ) in both numerics over ``--seeds``, and prints per
seed and numerics:

- the best reward found by iteration 1/4, 1/2, 3/4 and the end of the run;
- the mean training loss and the mean prediction error |V(s) − r| over the run, and over its
  last half;
- the iteration the two runs' proposals first differ at.

Each run keeps its store in ``--results`` (``benchmarks/results/ghs_numerics``, ignored by
git), so a rerun continues killed runs and reuses finished ones. Run:

    nice -n 10 .venv/bin/python benchmarks/bench_ghs_numerics.py --seeds 0 1 2 --iterations 40
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "benchmarks" / "results" / "ghs_numerics"
DTYPES = ("float64", "float32")


def run(job: tuple[str, str, str, int, int, Path]) -> tuple[str, int, float]:
    """One search to ``iterations`` (resuming its store); returns its wall seconds."""
    grammar, profile, dtype, seed, iterations, store = job
    from rgdsl.app.search_job import SearchRequest, prepare_search

    start = time.perf_counter()
    request = SearchRequest(
        grammar=grammar,
        iterations=iterations,
        backend="ghs",
        seed=seed,
        profile=profile,
        options={"dtype": dtype},
        store_path=store,
        threads=1,
    )
    prepare_search(request).run()
    return dtype, seed, time.perf_counter() - start


def curves(store: Path) -> dict[str, object]:
    """Best reward so far by iteration, the training records and the proposals' designs."""
    from rgdsl.store import Store

    with Store.open(store) as s:
        evaluations = list(s.iter_evaluations())
        training = list(s.iter_training())
    n = max((e.iteration for e in evaluations), default=-1) + 1
    best, out = -np.inf, []
    by_iteration = {e.iteration: e for e in evaluations}
    for i in range(n):
        e = by_iteration.get(i)
        if e is not None and e.reward is not None:
            best = max(best, e.reward)
        out.append(best)
    return {
        "best": out,
        "loss": [t.loss for t in training],
        "error": [t.prediction_error for t in training],
        "designs": [by_iteration[i].design_hash if i in by_iteration else "" for i in range(n)],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grammar", default="legged")
    parser.add_argument("--profile", default="quick")
    parser.add_argument("--iterations", type=int, default=40)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--jobs", type=int, default=1, help="searches at once (one core each)")
    parser.add_argument("--results", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    args.results.mkdir(parents=True, exist_ok=True)

    def store(dtype: str, seed: int) -> Path:
        return args.results / f"{args.grammar}-{args.profile}-{dtype}-s{seed}.sqlite"

    jobs = [
        (args.grammar, args.profile, d, s, args.iterations, store(d, s))
        for s in args.seeds
        for d in DTYPES
    ]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for dtype, seed, wall in pool.map(run, jobs):
            print(f"  {dtype} seed {seed}: {wall:.0f} s this sitting", file=sys.stderr)
    n = args.iterations
    marks = [max(1, n // 4), n // 2, 3 * n // 4, n]
    print(
        f"\nGHS on {args.grammar}, {args.profile} profile, {n} iterations (ε schedule over the "
        f"run), -j 1; {time.perf_counter() - t0:.0f} s wall this sitting"
    )
    print(
        f"| seed | numerics | best by it. {', '.join(map(str, marks))} | mean loss (all; "
        f"last half) | mean pred. error (all; last half) | first different proposal |"
    )
    print("|---|---|---|---|---|---|")
    for seed in args.seeds:
        c = {d: curves(store(d, seed)) for d in DTYPES}
        a, b = c["float64"]["designs"], c["float32"]["designs"]
        differ = [i for i, (x, y) in enumerate(zip(a, b, strict=False)) if x != y]
        first = str(differ[0]) if differ else "none"
        for d in DTYPES:
            best, loss, err = c[d]["best"], c[d]["loss"], c[d]["error"]
            half = len(loss) // 2
            bests = " / ".join(f"{best[m - 1]:.3f}" for m in marks if m <= len(best))
            print(
                f"| {seed} | {d} | {bests} | {np.mean(loss):.4f}; {np.mean(loss[half:]):.4f} | "
                f"{np.mean(err):.4f}; {np.mean(err[half:]):.4f} | "
                f"{first if d == 'float32' else ''} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
