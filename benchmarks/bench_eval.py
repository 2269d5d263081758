"""Evaluation throughput against the simulator's own speed limit.

For a few designs (real designs derived from the original apr30 grammar when the shared
grammars are present, the hand-written control test robots otherwise) this prints:

- ``floor``: raw ``mujoco.rollout`` sim steps per second on 1 thread for the same model,
  batch and rollout length as one MPPI update (random zero-order-hold controls);
- ``eval``: sim steps per second of a full evaluation on 1 thread;
- ``ratio``: eval / floor, the fraction of the floor the evaluation reaches (target ≥ 0.85);
  the floor's random controls make different contacts than MPPI's, so this is approximate;
- ``in-C``: the fraction of the 1-thread evaluation's wall time spent inside MuJoCo's
  rollout call for exactly the evaluation's own rollouts (the precise overhead measure);
- wall time with 1 and N threads and the scaling efficiency t1 / (N·tN) (target ≥ 0.8).

Run: ``.venv/bin/python benchmarks/bench_eval.py [--profile quick|paper] [-j N]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import mujoco
import mujoco.rollout
import numpy as np

from rgdsl.control import get_profile, initial_state, run_episode
from rgdsl.control.testmodels import load_legged_robot

SHARED = Path(__file__).resolve().parents[1] / "../shared/original-grammars/grammar_apr30.dot"
#: (label, rule indices) of apr30 designs, small to large
DESIGNS = [
    (
        "apr30 frozen-lake (README)",
        [0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8],
    ),
]


def real_models() -> list[tuple[str, mujoco.MjModel]]:
    """Derived designs compiled on the flat terrain (empty if a stage is missing)."""
    try:
        from rgdsl.derive import replay, replay_indices
        from rgdsl.lang.dot_import import load_dot
        from rgdsl.mjcf.compile import compile_model
        from rgdsl.robot import build_robot
        from rgdsl.terrain import load_terrain
    except ImportError:
        return []
    if not SHARED.is_file():
        return []
    grammar = load_dot(str(SHARED))
    flat = load_terrain("flat")
    out = []
    for label, seq in DESIGNS:
        robot = build_robot(replay(grammar, replay_indices(grammar, seq)))
        out.append((label, compile_model(robot, flat)))
    return out


def floor_steps_per_second(model: mujoco.MjModel, nsample: int, nstep: int, repeat: int) -> float:
    """Raw rollout speed on 1 thread from the start state (the best of ``repeat`` runs)."""
    state = initial_state(model)
    rng = np.random.default_rng(0)
    control = np.repeat(rng.normal(0, 0.15, (nsample, nstep // 16, model.nu)), 16, axis=1)
    datas = [mujoco.MjData(model)]
    best = 0.0
    with mujoco.rollout.Rollout(nthread=0) as pool:
        for _ in range(repeat):
            t = time.perf_counter()
            pool.rollout(model, datas, state, control, nstep=nstep)
            best = max(best, nsample * nstep / (time.perf_counter() - t))
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="quick", choices=["quick", "paper", "tiny"])
    parser.add_argument("-j", "--threads", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=2, help="runs per thread count")
    args = parser.parse_args()
    config = get_profile(args.profile)
    models = [
        *real_models(),
        ("hand-written 2 legs x 1 hinge", load_legged_robot(2, 1)),
        ("hand-written 4 legs x 2 hinges", load_legged_robot(4, 2)),
    ]
    print(f"profile {args.profile}: {config.sim_steps:,} sim steps per evaluation")
    head = f"{'design':30} {'nu':>3} {'floor/s':>8} {'eval/s':>8} {'ratio':>5} {'in-C':>5} "
    head += f"{'t1 [s]':>7} {f't{args.threads} [s]':>7} {'scaling':>7}"
    print(head)
    for label, model in models:
        floor = floor_steps_per_second(model, config.samples, config.horizon * 16, 3)
        state = initial_state(model)
        # alternate 1 and N threads and keep the best of each: the box is shared and noisy
        runs: dict[int, list] = {1: [], args.threads: []}
        for _ in range(args.repeat):
            for n in runs:
                runs[n].append(run_episode(model, state, dataclasses.replace(config, nthread=n)))
        one = min(runs[1], key=lambda r: r.timings["total"])
        many = min(runs[args.threads], key=lambda r: r.timings["total"])
        t1, tn = one.timings["total"], many.timings["total"]
        print(
            f"{label:30} {model.nu:>3} {floor:>8,.0f} {one.steps_per_second:>8,.0f} "
            f"{one.steps_per_second / floor:>5.2f} {one.timings['sim'] / t1:>5.2f} "
            f"{t1:>7.2f} {tn:>7.2f} {t1 / (args.threads * tn):>7.2f}"
        )


if __name__ == "__main__":
    main()
