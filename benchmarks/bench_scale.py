"""How far one search driver scales: throughput, executor overhead, the driver's ceiling.

    .venv/bin/python benchmarks/bench_scale.py [--evals 8] [--jobs 2] [--skip-ray]
    .venv/bin/python benchmarks/bench_scale.py --driver-only --ghs-jobs 128 512

1. Quick-profile evaluations per hour (random search of the standard grammar on flat
   ground, one MuJoCo thread per evaluation) for serial, the process pool and Ray, each in
   batch and asynchronous mode, with the workers' utilisation: the evaluations' own time over
   wall time × workers.
2. Per-task overhead of each executor: a no-op task submitted and waited for, in ms.
3. The driver's ceiling: what the driver itself spends per evaluation (proposing, learning,
   committing to the store) for each backend, with a synthetic reward so that nothing is
   simulated, against one paper-profile evaluation (70.6 CPU-s, docs/evaluation.md): how many
   workers one driver keeps busy. ``--ghs-jobs J I`` adds GHS with ``-j J`` (one design
   phase of J proposals, one learning phase per J outcomes) over ``I`` iterations.

The machine may be shared: the figures are wall-clock and say so.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from rgdsl.app.evaluator import SimEvaluator
from rgdsl.lang import load_grammar
from rgdsl.search import GrammarSpace, Outcome, get_backend, run_search
from rgdsl.search.base import _run_one
from rgdsl.search.executors import ProcessPool, RayExecutor, SerialExecutor
from rgdsl.store import SearchMeta, Store

PAPER_EVAL_CPU_S = 70.6  # one paper-profile evaluation, FrozenLake design (docs/evaluation.md)


def _meta(backend: Any, jobs: int, seed: int = 0) -> SearchMeta:
    return SearchMeta(
        grammar_name="standard",
        grammar_hash=backend.space.grammar.content_hash,
        grammar_text="",
        terrain="flat",
        evaluator_config={"bench": True},
        search_config=backend.config_dict(),
        backend=backend.name,
        seed=seed,
        batch=jobs,
    )


def synthetic_reward(state: Any, seed: int) -> Outcome:
    """Favours large designs, so GHS's greedy walks grow as they do on real rewards."""
    return Outcome(float(len(state.rules)) / 10.0 + (seed % 7) * 1e-3, "")


def _noop(state: Any, seed: int) -> Outcome:
    return Outcome(0.0, "")


def throughput(space: Any, evals: int, jobs: int, executor: Any, asynchronous: bool) -> dict:
    cls = get_backend("random")
    backend = cls(space, seed=1)
    with tempfile.TemporaryDirectory() as tmp:
        store, _ = Store.open_or_create(Path(tmp) / "s.sqlite", _meta(backend, jobs, 1))
        evaluate = SimEvaluator("flat", "quick", nthread=1)
        start = time.perf_counter()
        run_search(
            backend,
            space,
            evaluate,
            store,
            iterations=evals,
            seed=1,
            workers=jobs,
            executor=executor,
            asynchronous=asynchronous,
        )
        wall = time.perf_counter() - start
        rows = [r for r in store.iter_evaluations() if r.worker not in ("store", "lost")]
        store.close()
    busy = sum(r.wall_time for r in rows)
    return {
        "evaluations": len(rows),
        "per_hour": len(rows) / wall * 3600,
        "utilisation": busy / (wall * jobs),
        "wall": wall,
    }


def overhead_ms(executor: Any, space: Any, n: int = 100) -> float:
    state = space.initial()
    executor.submit(_run_one, _noop, state, 0).result()  # warm: workers started
    start = time.perf_counter()
    for i in range(n):
        executor.submit(_run_one, _noop, state, i).result()
    return (time.perf_counter() - start) / n * 1000


def driver_cost(
    space: Any, algo: str, iterations: int, jobs: int = 1
) -> tuple[float, int, float, float, float]:
    """Seconds the driver spends per evaluation (all of it: the evaluator is trivial), with
    ``jobs`` evaluations per batch (run one after another in the driver): mean, count,
    late-run mean, and of the mean the backend's propose (design) and observe (learning)
    parts."""
    cls = get_backend(algo)
    options = {"num_iterations": iterations} if algo == "ghs" else {}
    backend = cls(space, cls.config_from_dict(options), seed=0)
    spent = {"propose": 0.0, "observe": 0.0}
    for name in spent:
        inner = getattr(backend, name)

        def timed(*a: Any, _inner: Any = inner, _name: str = name) -> Any:
            t0 = time.perf_counter()
            try:
                return _inner(*a)
            finally:
                spent[_name] += time.perf_counter() - t0

        setattr(backend, name, timed)
    times: list[float] = []
    last = [time.perf_counter()]

    def tick(_: Any) -> None:
        now = time.perf_counter()
        times.append(now - last[0])
        last[0] = now

    with tempfile.TemporaryDirectory() as tmp:
        store, _ = Store.open_or_create(Path(tmp) / "s.sqlite", _meta(backend, jobs))
        start = time.perf_counter()
        last[0] = start
        run_search(
            backend,
            space,
            synthetic_reward,
            store,
            iterations=iterations,
            seed=0,
            workers=jobs,
            executor=SerialExecutor(),
            progress=tick,
        )
        wall = time.perf_counter() - start
        n = store.count_evaluations()
        store.close()
    tail = times[-max(1, len(times) // 4) :]  # the late run (GHS: mostly greedy walks)
    late = sum(tail) / (len(tail) * jobs)  # progress ticks once per batch
    return wall / n, n, late, spent["propose"] / n, spent["observe"] / n


def _ceiling(space: Any, iterations: tuple[int, int, int], ghs_jobs: list[tuple[int, int]]) -> None:
    print("\n## the driver's ceiling (synthetic reward, nothing simulated)")
    print(
        "| backend | -j | evaluations | driver s/eval (mean) | of which design / learning | "
        f"late-run s/eval | workers kept busy at {PAPER_EVAL_CPU_S} s/eval (mean / late) |"
    )
    print("|---|---|---|---|---|---|---|")
    runs = [(a, i, 1) for a, i in zip(("random", "mcts"), iterations, strict=False)]
    runs += [("ghs", iterations[2], 1)] + [("ghs", i, j) for j, i in ghs_jobs]
    for algo, iters, jobs in runs:
        if iters <= 0:
            continue
        mean, n, late, design, learn = driver_cost(space, algo, iters, jobs)
        print(
            f"| {algo} | {jobs} | {n} | {mean:.4f} | {design:.4f} / {learn:.4f} | {late:.4f} | "
            f"{PAPER_EVAL_CPU_S / mean:,.0f} / {PAPER_EVAL_CPU_S / late:,.0f} |",
            flush=True,
        )
    print(f"\nload average at end: {os.getloadavg()[0]:.1f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evals", type=int, default=8, help="iterations per throughput run")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--skip-ray", action="store_true")
    ap.add_argument(
        "--driver-iterations",
        type=int,
        nargs=3,
        default=(200, 200, 20),
        metavar=("RANDOM", "MCTS", "GHS"),
        help="iterations of each backend for the driver's ceiling (0 skips one)",
    )
    ap.add_argument(
        "--ghs-jobs",
        type=int,
        nargs=2,
        action="append",
        default=[],
        metavar=("JOBS", "ITERATIONS"),
        help="also measure GHS's driver with -j JOBS over ITERATIONS (repeatable; e.g. 128 512)",
    )
    ap.add_argument("--driver-only", action="store_true", help="only the driver's ceiling")
    args = ap.parse_args()
    os.environ.pop("RAY_ADDRESS", None)  # a local Ray instance, not somebody's cluster
    space = GrammarSpace(load_grammar("standard"))
    print(f"load average at start: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")

    if args.driver_only:
        _ceiling(space, args.driver_iterations, args.ghs_jobs)
        return
    pools: dict[str, Any] = {"serial": SerialExecutor(), "process": ProcessPool(args.jobs)}
    if not args.skip_ray:
        pools["ray"] = RayExecutor(args.jobs)

    print("\n## per-task overhead (no-op task, submit and wait), ms")
    print("| executor | ms/task |\n|---|---|")
    for name, pool in pools.items():
        print(f"| {name} | {overhead_ms(pool, space):.2f} |")

    print(f"\n## quick-profile evaluations per hour ({args.evals} random iterations each)")
    print("| executor | mode | -j | evaluations | evals/hour | utilisation | wall s |")
    print("|---|---|---|---|---|---|---|")
    for name, pool in pools.items():
        jobs = 1 if name == "serial" else args.jobs
        for mode in ("batch", "async") if jobs > 1 else ("batch",):
            r = throughput(space, args.evals, jobs, pool, mode == "async")
            print(
                f"| {name} | {mode} | {jobs} | {r['evaluations']} | {r['per_hour']:.0f} | "
                f"{r['utilisation']:.0%} | {r['wall']:.1f} |"
            )
    for pool in pools.values():
        pool.shutdown()

    _ceiling(space, args.driver_iterations, args.ghs_jobs)


if __name__ == "__main__":
    main()
