"""Benchmark: CPU-minutes until a search first finds a walker (issue 14's headline figure).

A walker is a design whose full-profile reward (``--profile``, the paper's by default) on
``--terrain`` (flat) is at least ``--threshold`` (5.5, about 0.75 m/s). Each run is one real
search (``rgdsl.app.search_job``: the grammar, MuJoCo + MPPI, a results store), ``-j 1`` with
one MuJoCo thread, in a process of its own; a :class:`rgdsl.search.stopping.CpuWatch` gives
every stored evaluation the CPU seconds the search had spent when it was in (the driver's
design and learning phases and the evaluations: this process's ``getrusage`` and that of its
children), and stops the search at the first walker or once the run's CPU cap is spent. A run
without a walker within its cap is *censored* and shows as ``> cap``; the median is given
only where it is known, else what it exceeds.

Variants (``--variants``), each over ``--seeds``:

- ``ghs-screen``: GHS whose evaluator screens every candidate (``rgdsl.app.screening``: the
  ``--screen-profile``, quick, its episode stopped after ``--stop-after`` 16 of its 48 control
  steps when the running reward is below the bar, the default bar: at least 4.01 and at most
  0.2 below the best screening score so far) and confirms at the full profile only those
  that reach it;
- ``ghs-screen-4.2``: ``ghs-screen`` with the bar's floor at 4.2 instead of 4.01 (the floor
  ``benchmarks/bench_screen_floor.py`` found to keep every random-screen run's best design
  while confirming far fewer designs that barely move);
- ``random-screen``: random search with the same screening;
- ``ghs``: GHS, every candidate evaluated at the full profile;
- ``random``: random search, every candidate evaluated at the full profile.

A screened-out design has no full-profile reward (the store keeps its screening score
apart), so only a confirmed design can be the walker.

GHS's ε schedule (``num_iterations``) is fixed per variant (``--ghs-schedule``), not tied to
the cap, so a run continued with a larger cap is the same search.

Resumable: ``--results DIR`` (default ``benchmarks/results/time_to_walker``) keeps each run's
store (``VARIANT-sSEED.sqlite``, ignored by git), a copy of it without checkpoints to commit
(``VARIANT-sSEED.evaluations.db``, written after each sitting; a checkout without the store
continues from it) and its ticks (``VARIANT-sSEED.json``, rewritten after every evaluation).
Rerunning reuses finished runs, continues a killed one from its store, and continues a capped
one when ``--cap`` is larger than what it spent (replayed evaluations are served from the
store and their replay is not counted). ``--no-run`` only prints the table of what is saved.

    nice -n 10 .venv/bin/python benchmarks/bench_time_to_walker.py --variants ghs random \
        --seeds 0 1 2 --cap 30
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sqlite3
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rgdsl.search.stopping import CpuWatch, StopSearch, Tick, summarise, time_to_target

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "benchmarks" / "results" / "time_to_walker"
#: more iterations than any cap affords: the cap or the walker ends a run
ITERATIONS = 100_000


@dataclass(frozen=True)
class Variant:
    """One way of searching: a backend, its ε schedule and its screening."""

    backend: str
    #: GHS ε schedule length (num_iterations) unless --ghs-schedule says otherwise: about
    #: the iterations a 30 CPU-minute cap affords at the variant's cost per iteration
    schedule: int | None = None
    #: whether the evaluator screens (--screen-profile, --stop-after; the default bar)
    screened: bool = False
    #: the screen's floor where it is not the default (rgdsl.app.screening.DEFAULT_FLOOR)
    floor: float | None = None


VARIANTS: dict[str, Variant] = {
    "ghs-screen": Variant("ghs", schedule=150, screened=True),
    # the floor benchmarks/bench_screen_floor.py found to keep random search's best designs
    "ghs-screen-4.2": Variant("ghs", schedule=150, screened=True, floor=4.2),
    "random-screen": Variant("random", screened=True),
    "ghs": Variant("ghs", schedule=25),
    "random": Variant("random"),
}


def identity(name: str, seed: int, args: argparse.Namespace) -> dict[str, Any]:
    """What a saved run must match to be continued or reused."""
    variant = VARIANTS[name]
    out: dict[str, Any] = {
        "variant": name,
        "backend": variant.backend,
        "seed": seed,
        "grammar": args.grammar,
        "terrain": args.terrain,
        "profile": args.profile,
    }
    if variant.backend == "ghs":
        out["schedule"] = args.ghs_schedule or variant.schedule
    if variant.screened:
        out["screening"] = {"profile": args.screen_profile, "stop_after": args.stop_after}
        if variant.floor is not None:
            out["screening"]["floor"] = variant.floor
    return out


def request_for(name: str, seed: int, args: argparse.Namespace, store: Path) -> Any:
    from rgdsl.app.screening import Screening
    from rgdsl.app.search_job import SearchRequest

    variant = VARIANTS[name]
    ident = identity(name, seed, args)
    options = {"num_iterations": ident["schedule"]} if variant.backend == "ghs" else {}
    return SearchRequest(
        grammar=args.grammar,
        iterations=ITERATIONS,
        terrain=args.terrain,
        backend=variant.backend,
        seed=seed,
        jobs=1,
        threads=1,
        profile=args.profile,
        options=options,
        store_path=store,
        screening=Screening(**ident["screening"]) if variant.screened else None,
    )


def score(record: Any) -> float | None:
    """A stored evaluation's full-profile reward (``None``: invalid, or screened out, when
    the store keeps only the screening score, apart)."""
    return record.reward if record.fidelity == "full" else None


def load_run(path: Path) -> dict[str, Any] | None:
    return json.loads(path.read_text()) if path.exists() else None


def save_run(path: Path, run: dict[str, Any]) -> None:
    """Written whole and renamed into place, so a kill never leaves half a file."""
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(run, indent=1))
    os.replace(tmp, path)


def needs_running(run: dict[str, Any] | None, args: argparse.Namespace) -> bool:
    """Whether a saved run (or none) must run further to answer this threshold and cap."""
    if run is None:
        return True
    ticks = [Tick.from_dict(t) for t in run["ticks"]]
    if time_to_target(ticks, args.threshold) is not None:
        return False
    if run.get("status") == "exhausted":
        return False
    return run.get("cpu_s", 0.0) < args.cap * 60


def archive(store: Path, copy: Path) -> None:
    """A copy of ``store`` without its checkpoints (GHS's are megabytes), small enough to
    commit. Resuming from it replays the search from its first evaluation, every stored
    result served from the store (docs/search.md), and the watch does not count the replay."""
    tmp = copy.with_name(copy.name + ".tmp")
    tmp.unlink(missing_ok=True)
    with closing(sqlite3.connect(store)) as src, closing(sqlite3.connect(tmp)) as dst:
        src.backup(dst)
        dst.execute("DELETE FROM checkpoints")
        dst.commit()
        dst.execute("PRAGMA journal_mode=DELETE")
        dst.execute("VACUUM")
    os.replace(tmp, copy)


def run_one(name: str, seed: int, args: argparse.Namespace, folder: Path) -> dict[str, Any]:
    """Run (or continue) one search until its first walker or its cap; its saved record."""
    from rgdsl.app.search_job import prepare_search

    path = folder / f"{name}-s{seed}.json"
    store = folder / f"{name}-s{seed}.sqlite"  # the live store (git ignores it)
    kept = folder / f"{name}-s{seed}.evaluations.db"  # its committed copy
    ident = identity(name, seed, args)
    run = load_run(path)
    if run is not None and run["identity"] != ident:
        raise SystemExit(
            f"{path} holds a different run ({run['identity']}, not {ident}); pass another "
            f"--results folder or remove that run's .json and .sqlite"
        )
    if not needs_running(run, args):
        return run
    run = run or {"identity": ident, "ticks": [], "cpu_s": 0.0, "wall_s": 0.0, "sittings": []}
    ticks = [Tick.from_dict(t) for t in run["ticks"]]

    def save(all_ticks: list[Tick]) -> None:
        run["ticks"] = [t.to_dict() for t in all_ticks]
        run["cpu_s"] = all_ticks[-1].cpu_s
        run["status"] = "running"
        save_run(path, run)

    watch = CpuWatch(
        score=score, threshold=args.threshold, budget_s=args.cap * 60, ticks=ticks, save=save
    )
    if not store.exists() and kept.exists():  # a checkout: continue from the copy
        shutil.copyfile(kept, store)
    if ticks and not store.exists():
        raise SystemExit(
            f"{path} has {len(ticks)} evaluations but neither {store.name} nor {kept.name} "
            f"is in {folder}: restore one, or remove {path.name} to start the run over"
        )
    start = time.monotonic()
    job = prepare_search(request_for(name, seed, args, store))
    try:
        job.run(progress=watch, on_open=lambda _resumed: watch.open(job.store_path))
        status = "exhausted"  # the space or the iterations ran out first
    except StopSearch as stop:
        status = "found" if stop.reason == "target" else "capped"
    finally:
        watch.close()
    wall = time.monotonic() - start
    run["ticks"] = [t.to_dict() for t in watch.ticks]
    run["cpu_s"] = watch.ticks[-1].cpu_s if watch.ticks else 0.0
    run["wall_s"] = run.get("wall_s", 0.0) + wall
    run["status"] = status
    run["sittings"].append(
        {
            "ended": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "cap_min": args.cap,
            "threshold": args.threshold,
            "wall_s": wall,
            "cpu_s": run["cpu_s"],
            "load": list(os.getloadavg()),
        }
    )
    save_run(path, run)
    archive(store, kept)
    return run


def row_of(run: dict[str, Any], args: argparse.Namespace) -> dict[str, Any]:
    """One run's figures at this threshold and cap."""
    ticks = [Tick.from_dict(t) for t in run["ticks"]]
    hit = time_to_target(ticks, args.threshold)
    cap_s = args.cap * 60
    minutes = hit.cpu_s / 60 if hit is not None and hit.cpu_s <= cap_s else None
    # what the run had seen by its walker, or by the cap
    seen = [t for t in ticks if (t.index <= hit.index if minutes is not None else t.cpu_s <= cap_s)]
    scores = [t.score for t in seen if t.score is not None]
    spent = min(run.get("cpu_s", 0.0), cap_s)
    complete = (
        minutes is not None or run.get("cpu_s", 0.0) >= cap_s or run.get("status") == "exhausted"
    )
    return {
        "variant": run["identity"]["variant"],
        "seed": run["identity"]["seed"],
        "numerics": numerics_of(run, args.results),
        "minutes": minutes,
        "evaluations": len(seen),
        "full": sum(t.reward is not None for t in seen),
        "best": max(scores) if scores else None,
        "spent_min": spent / 60,
        "complete": complete,
        "wall_min": run.get("wall_s", 0.0) / 60,
    }


def numerics_of(run: dict[str, Any], folder: Path) -> str:
    """The GHS network's dtype a run's store records (``-`` for random search): float32 became
    the default on 2026-12-15, and a resumed store keeps its own, so a table may mix them."""
    from rgdsl.diag import StoreError
    from rgdsl.store import Store

    if run["identity"]["backend"] != "ghs":
        return "-"
    stem = f"{run['identity']['variant']}-s{run['identity']['seed']}"
    for path in (folder / f"{stem}.sqlite", folder / f"{stem}.evaluations.db"):
        if path.exists():
            try:
                with Store.open(path) as store:
                    return str(store.meta.search_config.get("dtype", "?"))
            except StoreError:
                continue
    return "?"


def mins(x: float) -> str:
    """CPU-minutes to the figure that still says something (seconds show under a minute)."""
    return f"{x:.2f}" if x < 1 else f"{x:.1f}"


def print_tables(rows: list[dict[str, Any]], args: argparse.Namespace) -> None:
    print(
        f"\n{args.grammar} on {args.terrain}: CPU-minutes until the first design with "
        f"{args.profile}-profile reward >= {args.threshold}, cap {args.cap:g} CPU-min per run"
    )
    print(
        f"| variant | seed | GHS numerics | CPU-min to walker | evaluations | at {args.profile} "
        f"profile | best {args.profile} reward | CPU-min spent |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        found = mins(r["minutes"]) if r["minutes"] is not None else f"> {args.cap:g}"
        if not r["complete"]:
            found = f"unfinished (> {mins(r['spent_min'])})"
        best = "-" if r["best"] is None else f"{r['best']:.3f}"
        print(
            f"| {r['variant']} | {r['seed']} | {r['numerics']} | {found} | {r['evaluations']} "
            f"| {r['full']} | {best} | {mins(r['spent_min'])} |"
        )
    print("\n| variant | runs | walkers | median CPU-min | range CPU-min |")
    print("|---|---|---|---|---|")
    for name in args.variants:
        mine = [r for r in rows if r["variant"] == name and r["complete"]]
        if not mine:
            continue
        s = summarise([r["minutes"] for r in mine], cap=args.cap)
        median = mins(s.median) if s.median is not None else f"> {mins(s.median_above)}"
        low = "-" if s.low is None else mins(s.low)
        high = f"> {args.cap:g}" if s.high is None else mins(s.high)
        span = f"{low} .. {high}" if s.found else f"all > {args.cap:g}"
        seeds = ",".join(str(r["seed"]) for r in mine)
        print(f"| {name} | {s.runs} (seeds {seeds}) | {s.found} | {median} | {span} |")
    skipped = [r for r in rows if not r["complete"]]
    if skipped:
        print(f"({len(skipped)} unfinished run(s) left out of the summary: rerun to continue)")


COLORS = {
    "ghs-screen": "C0",
    "ghs-screen-4.2": "C1",
    "random-screen": "C2",
    "ghs": "C9",
    "random": "C8",
}


def plot(saved: list[dict[str, Any]], args: argparse.Namespace) -> None:
    """Each run's best full-profile reward so far against its CPU-minutes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    labelled: set[str] = set()
    for run in saved:
        name = run["identity"]["variant"]
        xs, ys, best = [], [], None
        for t in (Tick.from_dict(d) for d in run["ticks"]):
            if t.score is not None and (best is None or t.score > best):
                best = t.score
                xs.append(t.cpu_s / 60)
                ys.append(best)
        if not xs:
            continue
        xs.append(min(run.get("cpu_s", 0.0), args.cap * 60) / 60)
        ys.append(ys[-1])
        label = None if name in labelled else name
        labelled.add(name)
        ax.step(xs, ys, where="post", color=COLORS.get(name), label=label, alpha=0.8)
    ax.axhline(args.threshold, color="k", lw=0.8, ls="--")
    ax.axvline(args.cap, color="k", lw=0.8, ls=":")
    ax.set_xlabel("CPU-minutes of the search")
    ax.set_ylabel(f"best {args.profile}-profile reward so far")
    ax.set_title(f"{args.grammar} / {args.terrain}: walker at >= {args.threshold}")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    args.plot.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.plot, dpi=120)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grammar", default="standard")
    parser.add_argument("--terrain", default="flat")
    parser.add_argument("--profile", default="paper", help="the profile a walker is judged by")
    parser.add_argument("--threshold", type=float, default=5.5)
    parser.add_argument(
        "--screen-profile", default="quick", help="the screened variants' screening profile"
    )
    parser.add_argument(
        "--stop-after",
        type=int,
        default=16,
        help="control steps a screening episode runs before it may be stopped (0: never)",
    )
    parser.add_argument("--cap", type=float, default=30.0, help="CPU-minutes per run")
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--ghs-schedule", type=int, default=None, help="GHS num_iterations")
    parser.add_argument("--jobs", type=int, default=1, help="runs at once (one core each)")
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--no-run", action="store_true", help="print what is saved; run nothing")
    parser.add_argument("--plot", type=Path, default=None, help="save the runs' curves here")
    args = parser.parse_args(argv)
    if args.stop_after == 0:
        args.stop_after = None

    print(f"load average at the start: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    folder = args.results
    folder.mkdir(parents=True, exist_ok=True)
    runs = [(name, seed) for name in args.variants for seed in args.seeds]
    saved: dict[tuple[str, int], dict[str, Any]] = {}
    if args.no_run:
        for name, seed in runs:
            run = load_run(folder / f"{name}-s{seed}.json")
            if run is not None and run["identity"] == identity(name, seed, args):
                saved[name, seed] = run
    else:
        with ProcessPoolExecutor(max(1, args.jobs)) as pool:
            futures = {(n, s): pool.submit(run_one, n, s, args, folder) for n, s in runs}
            for key, future in futures.items():
                saved[key] = run = future.result()
                row = row_of(run, args)
                found = "no walker" if row["minutes"] is None else f"{mins(row['minutes'])} CPU-min"
                print(
                    f"  {key[0]} seed {key[1]}: {found}, {row['evaluations']} evaluations, "
                    f"{mins(row['spent_min'])} CPU-min",
                    file=sys.stderr,
                    flush=True,
                )
    rows = [row_of(saved[k], args) for k in runs if k in saved]
    print_tables(rows, args)
    if args.plot is not None:
        plot([saved[k] for k in runs if k in saved], args)
        print(f"plot: {args.plot}")
    print(f"load average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
