"""Do the quick and paper profiles rank designs alike? (docs/evaluation.md's profile table)

Five designs of the standard grammar on flat ground: the README FrozenLake sequence and the
first four complete, non-self-colliding random derivations with at least 4 hinges
(``random_derivation(standard, default_rng(11))``, called A-D by falling hinge count).
Each is evaluated with the default evaluator at the quick profile (seeds 0 and 1) and the
paper profile (seed 0), one MuJoCo thread per evaluation, ``-j`` evaluations in parallel;
the table is the one in docs/evaluation.md.

Run: ``.venv/bin/python benchmarks/bench_profiles.py [-j 2] [--actuator bullet] [--json out]``
(about 10 evaluations' worth of paper-profile CPU time).
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

FROZEN_LAKE = "0,1,1,1,6,7,10,11,13,2,4,3,4,16,8,14,4,8,3,15,15,5,3,9,8"


def designs() -> list[tuple[str, list[int]]]:
    """(label, rule indices) of the five designs, in the table's order."""
    from rgdsl.derive import random_derivation, replay
    from rgdsl.derive.design import is_complete
    from rgdsl.lang import load_grammar
    from rgdsl.mjcf.compile import check_design
    from rgdsl.robot import build_robot

    grammar = load_grammar("standard")
    out = [("README FrozenLake sequence", [int(x) for x in FROZEN_LAKE.split(",")])]
    rng = np.random.default_rng(11)
    found: list[tuple[int, list[int]]] = []
    while len(found) < 4:
        derivation = random_derivation(grammar, rng)
        graph = replay(grammar, derivation)
        if not is_complete(graph):
            continue
        robot = build_robot(graph)
        if len(robot.dof_links) < 4 or check_design(robot) is not None:
            continue
        # random walks take each rule at its first match, so rule indices replay them
        found.append((len(robot.dof_links), derivation.rule_indices(grammar)))
    found.sort(key=lambda item: -item[0])
    out += [(f"random derivation {'ABCD'[k]}", indices) for k, (_, indices) in enumerate(found)]
    return out


def run(job: tuple[int, list[int], str, int, str]) -> tuple[int, str, int, float | None, int]:
    index, indices, profile, seed, actuator = job
    from rgdsl.derive import replay, replay_indices
    from rgdsl.exec import evaluate
    from rgdsl.lang import load_grammar
    from rgdsl.robot import build_robot

    grammar = load_grammar("standard")
    robot = build_robot(replay(grammar, replay_indices(grammar, indices)))
    result = evaluate(
        robot, terrain="flat", profile=profile, seed=seed, nthread=1, actuator=actuator
    )
    return index, profile, seed, result.reward, len(robot.dof_links)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-j", "--jobs", type=int, default=2)
    parser.add_argument("--actuator", default="bullet")
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    t0 = time.perf_counter()
    found = designs()
    jobs = [
        (i, indices, profile, seed, args.actuator)
        for profile, seed in (("paper", 0), ("quick", 0), ("quick", 1))
        for i, (_, indices) in enumerate(found)
    ]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(run, jobs))
    print(f"{'design':28} {'hinges':>6} {'quick (seed 0 / 1)':>19} {'paper':>6}")
    out = []
    for i, (label, indices) in enumerate(found):
        mine = {(r[1], r[2]): r[3] for r in rows if r[0] == i}
        hinges = next(r[4] for r in rows if r[0] == i)
        quick = f"{mine['quick', 0]:.3f} / {mine['quick', 1]:.3f}"
        print(f"{label:28} {hinges:>6} {quick:>19} {mine['paper', 0]:6.3f}")
        quick_rewards = [mine["quick", 0], mine["quick", 1]]
        out.append({"design": label, "indices": indices, "hinges": hinges,
                    "quick": quick_rewards, "paper": mine["paper", 0]})  # fmt: skip
    print(f"\nrun time {time.perf_counter() - t0:.0f} s ({args.actuator} actuators, flat)")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
