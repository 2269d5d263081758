"""Benchmark: GHS vs MCTS vs random search with the same evaluation budget.

Runs every algorithm for ``--budget`` iterations (one valid evaluation each; MCTS and random
also spend cheap invalid evaluations on self-colliding designs) with several seeds, on the
real evaluator (:func:`rgdsl.exec.evaluate`, MuJoCo + MPPI, one thread per run) with the
``quick`` profile by default, and prints:

- best reward after the budget (mean and range over seeds);
- average derivation steps of all evaluated designs and of the best 10 % (the paper's
  Table 3 uses the best 100 of 5,000);
- for GHS, the design-phase time per candidate and the learning-phase time per iteration
  (the paper: < 1 s and 6-8 s on their machine, with 2,000 iterations and a full pool).

and saves the cumulative-best curves (mean over seeds) to ``--plot``. The GHS ε schedule spans
the budget (``--ghs-schedule`` to change it), as ``rgc search`` does.

``--jobs`` runs that many (algorithm, seed) runs at once. ``--results DIR`` keeps each run's
results store and summary: rerunning the same command reuses finished runs and resumes a
killed one from its store, so a long comparison can be built up over several sittings.

    .venv/bin/python benchmarks/bench_search.py --budget 150 --seeds 0 1 2 --jobs 2 \
        --results bench-out
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from rgdsl.app.evaluator import SimEvaluator
from rgdsl.control.profiles import PROFILES
from rgdsl.lang import load_grammar
from rgdsl.search import GrammarSpace, get_backend, run_search
from rgdsl.store import SearchMeta, Store

COLORS = {"ghs": "C0", "mcts": "C1", "random": "C2"}


class Timed:
    """Wraps a backend's propose/observe to time the design and learning phases."""

    def __init__(self, backend: Any) -> None:
        self.backend = backend
        self.design: list[tuple[float, int]] = []  # (seconds, candidates)
        self.learn: list[float] = []
        propose, observe = backend.propose, backend.observe

        def timed_propose() -> Any:
            start = time.perf_counter()
            p = propose()
            if p is not None:
                self.design.append((time.perf_counter() - start, p.info.get("candidates", 1)))
            return p

        def timed_observe(p: Any, o: Any) -> Any:
            start = time.perf_counter()
            out = observe(p, o)
            self.learn.append(time.perf_counter() - start)
            return out

        backend.propose, backend.observe = timed_propose, timed_observe


def run_one(algo: str, seed: int, args: argparse.Namespace, folder: Path) -> dict[str, Any]:
    grammar = load_grammar(args.grammar)
    space = GrammarSpace(grammar)
    cls = get_backend(algo)
    values: dict[str, Any] = {"num_iterations": args.ghs_schedule} if algo == "ghs" else {}
    backend = cls(space, cls.config_from_dict(values), seed=seed)
    timed = Timed(backend)
    evaluator = SimEvaluator(args.terrain, args.profile, nthread=1)
    meta = SearchMeta(
        grammar.name,
        grammar.content_hash,
        "",
        args.terrain,
        {"profile": args.profile},
        backend.config_dict(),
        algo,
        seed,
    )
    start = time.perf_counter()
    store, _ = Store.open_or_create(folder / f"{algo}-{seed}.sqlite", meta)
    with store:
        # a killed benchmark resumes from its stores: finished evaluations are served, not rerun
        run_search(
            backend,
            space,
            evaluator,
            store,
            iterations=args.budget,
            seed=seed,
            checkpoint_every=10,
        )
        # a store extended past this budget by a longer run still gives this budget's figures
        rows = [r for r in store.iter_evaluations() if r.iteration < args.budget]
    wall = time.perf_counter() - start
    valid = [r for r in rows if r.valid]
    curve = np.maximum.accumulate([r.reward for r in valid]) if valid else np.array([])
    top = sorted(valid, key=lambda r: -r.reward)[: max(1, len(valid) // 10)]
    per_candidate = [t / max(n, 1) for t, n in timed.design]
    return {
        "algo": algo,
        "seed": seed,
        "best": float(curve[-1]) if len(curve) else float("nan"),
        "curve": [float(v) for v in curve],
        "evaluations": len(rows),
        "steps_all": float(np.mean([len(r.rule_indices) for r in rows])) if rows else 0.0,
        "steps_best": float(np.mean([len(r.rule_indices) for r in top])) if top else 0.0,
        "design_per_candidate": float(np.mean(per_candidate)) if per_candidate else 0.0,
        "learn_per_iteration": float(np.mean(timed.learn)) if timed.learn else 0.0,
        "sim_time": float(sum(r.wall_time for r in rows)),
        "wall": wall,
        "settings": _settings(args, algo),
    }


def _settings(args: argparse.Namespace, algo: str) -> dict[str, Any]:
    """What a saved run must match to be reused."""
    out = {k: getattr(args, k) for k in ("grammar", "terrain", "profile", "budget")}
    if algo == "ghs":
        out["ghs_schedule"] = args.ghs_schedule
    return out


def cached_or_run(algo: str, seed: int, args: argparse.Namespace, folder: Path) -> dict[str, Any]:
    """A finished run's saved summary when its settings match, else run (or resume) it."""
    summary = folder / f"{algo}-{seed}-n{args.budget}.json"
    if summary.exists():
        saved = json.loads(summary.read_text())
        if saved.get("settings") == _settings(args, algo):
            return saved
    result = run_one(algo, seed, args, folder)
    summary.write_text(json.dumps(result))
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grammar", default="standard")
    parser.add_argument("--terrain", default="flat")
    parser.add_argument("--profile", default="quick", choices=list(PROFILES))
    parser.add_argument("--budget", type=int, default=20, help="iterations per run")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--algos", nargs="+", default=["ghs", "mcts", "random"])
    parser.add_argument(
        "--ghs-schedule",
        type=int,
        default=None,
        help="GHS num_iterations, the ε schedule length (default: the budget; paper: 2000)",
    )
    parser.add_argument("--plot", type=Path, default=Path("benchmarks/bench_search.png"))
    parser.add_argument(
        "--jobs", type=int, default=1, help="runs at once (each evaluates on one thread)"
    )
    parser.add_argument(
        "--results",
        type=Path,
        default=None,
        help="keep each run's store and summary here: a rerun reuses finished runs and "
        "resumes killed ones (default: a temporary folder)",
    )
    args = parser.parse_args(argv)
    if args.ghs_schedule is None:
        args.ghs_schedule = args.budget

    with tempfile.TemporaryDirectory() as tmp:
        folder = args.results or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        runs = [(algo, seed) for algo in args.algos for seed in args.seeds]
        with ProcessPoolExecutor(max(1, args.jobs)) as pool:
            futures = [pool.submit(cached_or_run, a, s, args, folder) for a, s in runs]
            results = []
            for future in futures:
                r = future.result()
                results.append(r)
                print(
                    f"  {r['algo']:<6} seed {r['seed']}: best {r['best']:.3f} after "
                    f"{r['evaluations']} evaluations, {r['wall']:.0f} s",
                    file=sys.stderr,
                    flush=True,
                )

    print(
        f"\n{args.grammar} on {args.terrain}, profile {args.profile}, budget {args.budget} "
        f"iterations, seeds {args.seeds}"
    )
    head = (
        f"{'algo':<7}{'best (mean)':>12}{'range':>16}{'evals':>7}{'steps all':>11}"
        f"{'steps top10%':>14}{'design s/cand':>15}{'learn s/iter':>14}{'wall s':>8}"
    )
    print(head)
    print("-" * len(head))
    for algo in args.algos:
        rs = [r for r in results if r["algo"] == algo]
        best = [r["best"] for r in rs]
        design = np.mean([r["design_per_candidate"] for r in rs])
        learn = np.mean([r["learn_per_iteration"] for r in rs])
        print(
            f"{algo:<7}{np.mean(best):>12.3f}{f'{min(best):.3f}..{max(best):.3f}':>16}"
            f"{np.mean([r['evaluations'] for r in rs]):>7.0f}"
            f"{np.mean([r['steps_all'] for r in rs]):>11.1f}"
            f"{np.mean([r['steps_best'] for r in rs]):>14.1f}"
            f"{design:>15.3f}{learn if algo == 'ghs' else float('nan'):>14.3f}"
            f"{np.mean([r['wall'] for r in rs]):>8.0f}"
        )
    _plot(results, args)
    print(f"\nplot: {args.plot}")
    return 0


def _plot(results: list[dict[str, Any]], args: argparse.Namespace) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for algo in args.algos:
        curves = [np.asarray(r["curve"]) for r in results if r["algo"] == algo and r["curve"]]
        if not curves:
            continue
        n = min(len(c) for c in curves)
        stack = np.stack([c[:n] for c in curves])
        x = np.arange(1, n + 1)
        color = COLORS.get(algo)  # the same colour for an algorithm in every plot
        ax.plot(x, stack.mean(axis=0), label=algo, color=color)
        ax.fill_between(x, stack.min(axis=0), stack.max(axis=0), alpha=0.2, color=color)
    ax.set_xlabel("valid evaluations")
    ax.set_ylabel("cumulative max reward")
    ax.set_title(f"{args.grammar} / {args.terrain} / {args.profile}")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    args.plot.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.plot, dpi=120)


if __name__ == "__main__":
    sys.exit(main())
