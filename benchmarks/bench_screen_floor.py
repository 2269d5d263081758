"""Benchmark: what a higher screening floor would have saved the saved time-to-walker runs.

Screening confirms a design at the full profile when its screening score reaches the bar,
``max(floor, best screening score so far − margin)``; the default floor, 4.01, is "moving at
all", and early in every run it confirms designs that barely move, at about a CPU-minute each.
This re-scores the runs ``bench_time_to_walker.py`` saved (``--results``) for other floors,
without simulating: a design confirmed with a screening score below the new floor would have
been screened out instead, saving its confirmation.

Exact for **random search** (``random-screen`` runs): its proposals do not depend on what it
learns, so the same designs come with the same screening scores, and only the confirmations
below the floor disappear. A confirmation's cost is its evaluation's CPU time (the step
between two ticks) less the median cost of a screened-out evaluation of the same run. GHS runs
are not re-scored (what it learns, and so proposes, would change).

For each run and floor it prints the confirmations kept, the CPU-minutes the run would have
spent, the best full-profile reward and when it would have come. Run:

    .venv/bin/python benchmarks/bench_screen_floor.py --floors 4.01 4.05 4.1 4.2 4.3
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "benchmarks" / "results" / "time_to_walker"


def rescore(ticks: list[dict], records: list, floor: float) -> dict[str, float | int | None]:
    """One random-screen run's confirmations, CPU-minutes and best reward under ``floor``."""
    costs = np.diff([0.0] + [t["cpu_s"] for t in ticks])
    screened = [c for c, r in zip(costs, records, strict=False) if r.fidelity == "screen"]
    screen_cost = float(np.median(screened)) if screened else 0.0
    saved, kept, best, best_at = 0.0, 0, None, None
    for tick, cost, r in zip(ticks, costs, records, strict=False):
        confirmed = r.fidelity == "full" and r.screen_reward is not None
        if confirmed and r.screen_reward < floor:
            saved += max(0.0, float(cost) - screen_cost)
            continue
        if confirmed:
            kept += 1
            if r.reward is not None and (best is None or r.reward > best):
                best, best_at = r.reward, (tick["cpu_s"] - saved) / 60
    return {
        "kept": kept,
        "minutes": (ticks[-1]["cpu_s"] - saved) / 60 if ticks else 0.0,
        "best": best,
        "best_at": best_at,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--floors", type=float, nargs="+", default=[4.01, 4.05, 4.1, 4.2, 4.3])
    parser.add_argument("--results", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    from rgdsl.store import Store

    print("| run | floor | confirmations | CPU-min | best full reward | at CPU-min |")
    print("|---|---|---|---|---|---|")
    for path in sorted(args.results.glob("random-screen-s*.json")):
        run = json.loads(path.read_text())
        live = path.with_suffix(".sqlite")  # the run's store, else its committed copy
        source = live if live.exists() else path.with_name(f"{path.stem}.evaluations.db")
        with Store.open(source) as store:
            records = list(store.iter_evaluations())[: len(run["ticks"])]
        for floor in args.floors:
            r = rescore(run["ticks"], records, floor)
            best = "-" if r["best"] is None else f"{r['best']:.3f}"
            at = "-" if r["best_at"] is None else f"{r['best_at']:.1f}"
            print(
                f"| {path.stem} | {floor:.2f} | {r['kept']} | {r['minutes']:.1f} | {best} | {at} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
