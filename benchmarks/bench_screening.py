"""Benchmark: does screening change what a search finds, and what does it save? (issue 14)

For each seed, the same search twice: every design evaluated at full fidelity (``plain``), and
with screening (``screened``: ``--screen``, ``--stop-after``, ``--floor``, ``--margin``).
Each run is a real search (``rgdsl.app.search_job``: the grammar, MuJoCo + MPPI, a results
store) in a process of its own, evaluations in that process (one MuJoCo thread, no worker
pool), so the run's CPU time is that process's ``getrusage``: driver and simulation. Prints,
per seed, the best full-fidelity reward of each run (and whether it is the same design), the
CPU seconds of each and what screening did (designs screened out, episodes stopped early).

Random search proposes the same designs whatever their rewards (a screened-out design is a
valid result to it), so with ``--backend random`` both runs evaluate the same designs with
the same seeds and differ only where screening drops one; other backends learn from the
screened scores and may wander elsewhere.

Resumable: ``--results DIR`` keeps each run's store and its figures (``SEED-VARIANT.json``);
a run whose figures exist is not run again.

    nice -n 10 .venv/bin/python benchmarks/bench_screening.py --seeds 0 1 2 --iterations 40 \
        --profile quick --stop-after 16
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]

#: the child: one search, evaluations in-process, its own CPU seconds on stdout as JSON
CHILD = """
import json, resource, sys
from pathlib import Path
from rgdsl.app.screening import Screening
from rgdsl.app.search_job import SearchRequest, prepare_search
from rgdsl.search import FaultPolicy, run_search
from rgdsl.search.executors import SerialExecutor
from rgdsl.store import Store

a = json.loads(sys.argv[1])
screening = Screening(**a["screening"]) if a["screening"] else None
request = SearchRequest(
    grammar=a["grammar"], iterations=a["iterations"], terrain=a["terrain"],
    backend=a["backend"], seed=a["seed"], profile=a["profile"], threads=1,
    store_path=Path(a["store"]), screening=screening, options=a["options"],
)
job = prepare_search(request)
store, _ = Store.open_or_create(job.store_path, job.meta)
with store:
    summary = run_search(
        job.backend, job.space, job.evaluator, store, iterations=a["iterations"],
        seed=a["seed"], checkpoint_every=job.checkpoint_every, executor=SerialExecutor(),
        faults=FaultPolicy(),
    )
    rows = list(store.iter_evaluations())
use = resource.getrusage(resource.RUSAGE_SELF)
full = [r for r in rows if r.fidelity == "full" and r.reward is not None]
best = max(full, key=lambda r: (r.reward, -r.eval_index), default=None)
print(json.dumps({
    "cpu_s": use.ru_utime + use.ru_stime,
    "evaluations": len(rows),
    "simulated": summary.simulated,
    "best": None if best is None else best.reward,
    "best_design": None if best is None else best.design_hash,
    "screened_out": sum(r.screened_out for r in rows),
    "stopped": sum(r.stopped_at is not None for r in rows),
    "confirmed": sum(r.fidelity == "full" and r.screen_reward is not None for r in rows),
}))
"""


def run(args: argparse.Namespace, seed: int, variant: str) -> dict[str, Any]:
    """One search's figures, from ``--results`` if it was run before."""
    out = args.results / f"s{seed}-{variant}.json"
    if out.exists():
        return json.loads(out.read_text())
    screening = None
    if variant == "screened":
        screening = {
            "profile": args.screen,
            "stop_after": args.stop_after,
            "floor": args.floor,
            "margin": args.margin,
        }
    spec = {
        "grammar": args.grammar,
        "iterations": args.iterations,
        "terrain": args.terrain,
        "backend": args.backend,
        "seed": seed,
        "profile": args.profile,
        "store": str(args.results / f"s{seed}-{variant}.sqlite"),
        "screening": screening,
        "options": {"max_tries": 200} if args.backend == "random" else {},
    }
    done = subprocess.run(
        [sys.executable, "-c", CHILD, json.dumps(spec)],
        check=True,
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    figures = json.loads(done.stdout.strip().splitlines()[-1])
    figures["spec"] = spec
    out.write_text(json.dumps(figures, indent=1))
    return figures


def kept(args: argparse.Namespace, seed: int, above: float) -> str:
    """Of the designs the plain run scored at least ``above``, how many the screened run also
    scored in full (random search: both runs evaluate the same designs with the same seeds);
    ``-`` where the stores are not kept (git keeps only the figures)."""
    from rgdsl.store import Store

    if not all((args.results / f"s{seed}-{v}.sqlite").exists() for v in ("plain", "screened")):
        return "-"

    def rows(variant: str) -> dict[tuple[str, int], Any]:
        with Store.open(args.results / f"s{seed}-{variant}.sqlite") as store:
            return {(r.design_hash, r.eval_seed): r for r in store.iter_evaluations()}

    plain, screened = rows("plain"), rows("screened")
    good = [k for k, r in plain.items() if r.reward is not None and r.reward >= above]
    same = sum(k in screened and screened[k].fidelity == "full" for k in good)
    return f"{same} of {len(good)}"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--iterations", type=int, default=40)
    p.add_argument("--grammar", default="standard")
    p.add_argument("--terrain", default="flat")
    p.add_argument("--backend", default="random")
    p.add_argument("--profile", default="quick", help="the final (full) fidelity")
    p.add_argument("--screen", default=None, help="screening profile (default: --profile)")
    p.add_argument("--stop-after", type=int, default=16)
    p.add_argument("--floor", type=float, default=4.01)
    p.add_argument("--margin", type=float, default=0.2)
    p.add_argument("--results", type=Path, default=REPO / "benchmarks" / "results" / "screening")
    p.add_argument(
        "--moving",
        type=float,
        default=4.05,
        help="'kept' counts the plain run's designs scoring at least this (random search)",
    )
    args = p.parse_args()
    args.results.mkdir(parents=True, exist_ok=True)
    rows = []
    for seed in args.seeds:
        plain = run(args, seed, "plain")
        screened = run(args, seed, "screened")
        rows.append((seed, plain, screened))
    screen = f"{args.screen or args.profile} profile, stop after {args.stop_after}"
    print(
        f"{args.backend}, {args.grammar}, {args.terrain}, {args.iterations} iterations; final "
        f"{args.profile}; screen: {screen}, floor {args.floor}, margin {args.margin}"
    )
    print(
        "| seed | best, plain | best, screened | same design | CPU s, plain | CPU s, screened "
        f"| saved | screened out (stopped) | evaluations | kept (plain >= {args.moving}) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for seed, a, b in rows:
        keep = kept(args, seed, args.moving) if args.backend == "random" else "-"
        same = "yes" if a["best_design"] == b["best_design"] else "no"
        saved = 1.0 - b["cpu_s"] / a["cpu_s"]
        best_a = "-" if a["best"] is None else f"{a['best']:.4f}"
        best_b = "-" if b["best"] is None else f"{b['best']:.4f}"
        print(
            f"| {seed} | {best_a} | {best_b} | {same} | {a['cpu_s']:.0f} | {b['cpu_s']:.0f} "
            f"| {saved:.0%} | {b['screened_out']} ({b['stopped']}) | {a['evaluations']} / "
            f"{b['evaluations']} | {keep} |"
        )
    total_a = sum(a["cpu_s"] for _, a, _ in rows)
    total_b = sum(b["cpu_s"] for _, _, b in rows)
    print(
        f"total CPU: plain {total_a:.0f} s, screened {total_b:.0f} s "
        f"({1 - total_b / total_a:.0%} less)"
    )


if __name__ == "__main__":
    main()
