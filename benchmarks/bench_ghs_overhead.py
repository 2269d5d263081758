"""The search's own overhead: GHS's design and learning phases, float64 against float32.

GHS runs on the standard grammar with a *synthetic* reward (a smooth function of the
design's links and hinges plus a fixed per-design jitter, microseconds to compute), so the
times are the search's alone, not MuJoCo's. The ε schedule spans ``--iterations``, so the
run goes from random walks to greedy ones as a real search does. For each dtype and seed it
prints:

- ``design ms/cand``: design-phase time per candidate (a phase's time over its walks), the
  run's mean and its last quarter's (the greedy phase; issue 14's goal: ≤ 20 ms both);
- ``learn s/iter``: the learning phase (``opt_iter`` Adam steps) per iteration (goal ≤ 0.5 s);

and, for each seed, the two dtypes side by side: the first iteration whose proposal differs,
the mean training loss and prediction error of each, and the best reward each found, so a
change of dtype can be judged on its learning curve and not only on its speed.

Both dtypes run in the same process, alternating per seed, so a machine's load hits both
alike; the load average is printed with the table. Run:

    nice -n 10 .venv/bin/python benchmarks/bench_ghs_overhead.py --iterations 60 --seeds 0 1 2
"""

from __future__ import annotations

import argparse
import hashlib
import math
import os
import sys
import time
from typing import Any

import numpy as np

from rgdsl.lang import load_grammar
from rgdsl.search import GrammarSpace, Outcome
from rgdsl.search.ghs import GHSConfig, GHSSearch


def synthetic_reward(space: GrammarSpace, state: Any) -> float:
    """4 (standing still) + up to 2 for hinges, less for size, plus a fixed jitter: the
    network has something to learn, and nearby designs score differently."""
    x, _ = space.features(state)
    hinges = float(x[:, 2].sum())
    jitter = int(hashlib.sha1(state.key.encode()).hexdigest()[:8], 16) / 2**32
    return 4.0 + 2.0 * math.tanh(hinges / 8.0) - 0.02 * len(x) + 0.3 * (jitter - 0.5)


def run(space: GrammarSpace, dtype: str, seed: int, iterations: int) -> dict[str, Any]:
    search = GHSSearch(space, GHSConfig(num_iterations=iterations, dtype=dtype), seed=seed)
    design, learn, losses, errors, rewards, keys = [], [], [], [], [], []
    for _ in range(iterations):
        start = time.perf_counter()
        proposal = search.propose()
        mid = time.perf_counter()
        reward = synthetic_reward(space, proposal.state)
        learned = time.perf_counter()
        record = search.observe(proposal, Outcome(reward))
        end = time.perf_counter()
        design.append((mid - start) / proposal.info["candidates"])
        learn.append(end - learned)
        losses.append(record.loss)
        errors.append(record.prediction_error)
        rewards.append(reward)
        keys.append(proposal.state.key)
    late = design[3 * iterations // 4 :]
    return {
        "design": float(np.mean(design)),
        "design_late": float(np.mean(late)),
        "learn": float(np.mean(learn)),
        "loss": float(np.mean(losses)),
        "error": float(np.mean(errors)),
        "best": float(max(rewards)),
        "keys": keys,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=60)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--dtypes", nargs="+", default=["float64", "float32"])
    args = parser.parse_args(argv)
    space = GrammarSpace(load_grammar("standard"))
    results: dict[tuple[str, int], dict[str, Any]] = {}
    for seed in args.seeds:
        for dtype in args.dtypes:
            results[dtype, seed] = run(space, dtype, seed, args.iterations)
            r = results[dtype, seed]
            print(
                f"  {dtype} seed {seed}: design {1000 * r['design']:.1f} ms/cand, "
                f"learn {r['learn']:.3f} s/iter",
                file=sys.stderr,
                flush=True,
            )

    load = os.getloadavg()
    print(
        f"\nGHS overhead, standard grammar, synthetic reward, {args.iterations} iterations "
        f"(ε schedule over the run), seeds {args.seeds}; load average "
        f"{load[0]:.1f} {load[1]:.1f} {load[2]:.1f} on {os.cpu_count()} CPUs"
    )
    head = f"{'dtype':<9}{'design ms/cand':>16}{'late ms/cand':>14}{'learn s/iter':>14}"
    print(head)
    print("-" * len(head))
    for dtype in args.dtypes:
        rs = [results[dtype, s] for s in args.seeds]
        print(
            f"{dtype:<9}{1000 * np.mean([r['design'] for r in rs]):>16.1f}"
            f"{1000 * np.mean([r['design_late'] for r in rs]):>14.1f}"
            f"{np.mean([r['learn'] for r in rs]):>14.3f}"
        )
    if len(args.dtypes) == 2:
        a, b = args.dtypes
        print(f"\nlearning curve, {a} | {b}")
        head = (
            f"{'seed':<6}{'first different proposal':>26}{'mean loss':>22}"
            f"{'mean |pred - r|':>22}{'best reward':>18}"
        )
        print(head)
        print("-" * len(head))
        for s in args.seeds:
            ra, rb = results[a, s], results[b, s]
            differ = [
                i for i, (x, y) in enumerate(zip(ra["keys"], rb["keys"], strict=True)) if x != y
            ]
            first = str(differ[0]) if differ else "none"
            print(
                f"{s:<6}{first:>26}{ra['loss']:>11.4f} |{rb['loss']:>8.4f}"
                f"{ra['error']:>11.4f} |{rb['error']:>8.4f}"
                f"{ra['best']:>8.3f} |{rb['best']:>7.3f}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
