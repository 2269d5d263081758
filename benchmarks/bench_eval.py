"""Evaluation throughput against the simulator's own speed limit.

For a few designs (three derived from the shipped standard grammar, small to large, and
the hand-written control test robots) this prints:

- ``floor``: raw ``mujoco.rollout`` sim steps per second on 1 thread for the same model,
  batch and rollout length as one MPPI update (random zero-order-hold controls);
- ``eval``: sim steps per second of a full evaluation on 1 thread;
- ``ratio``: eval / floor, the fraction of the floor the evaluation reaches (target ≥ 0.85);
  the floor's random controls make different contacts than MPPI's, so this is approximate;
- ``in-C``: the fraction of the 1-thread evaluation's wall time spent inside MuJoCo's
  rollout call for exactly the evaluation's own rollouts (the precise overhead measure);
- wall time with 1 and N threads and the scaling efficiency t1 / (N·tN) (target ≥ 0.8).

Run: ``.venv/bin/python benchmarks/bench_eval.py [--profile quick|paper] [-j N]
[--actuator bullet|servo|constraint]`` (the hand-written robots keep their own actuators).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import mujoco
import mujoco.rollout
import numpy as np

from rgdsl.control import get_profile, initial_state, run_episode
from rgdsl.control.testmodels import load_legged_robot

#: (label, rule indices in the shipped standard grammar = the original apr30 numbering),
#: small to large; the first and last are random derivations (numpy rng 0, draws 0 and 35)
DESIGNS = [
    ("standard, 4 hinges", "0,12,10,3,1,3,1,1,1,2,16,9,13,6,10,13,5,3,3,7"),
    ("README frozen-lake, 10 hinges", "0,1,1,1,6,7,10,11,13,2,4,3,4,16,8,14,4,8,3,15,15,5,3,9,8"),
    ("standard, 16 hinges", "0,7,13,6,2,15,9,4,9,16,4,16,9,4,17,4,14,4,14,4,18,9,4,18,8,5,9,9,9"),
]


def _ints(text: str) -> list[int]:
    return [int(x) for x in text.split(",")]


def real_models(actuator: str | None = None) -> list[tuple[str, mujoco.MjModel]]:
    """Designs derived from the shipped grammar, compiled on the flat terrain with the
    ``actuator`` model (default: the evaluator's)."""
    from rgdsl.derive import replay, replay_indices
    from rgdsl.exec.evaluate import build_model
    from rgdsl.lang import load_grammar

    grammar = load_grammar("standard")
    return [
        (
            label,
            build_model(
                replay(grammar, replay_indices(grammar, _ints(seq))), "flat", actuator=actuator
            ),
        )
        for label, seq in DESIGNS
    ]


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
    parser.add_argument(
        "--actuator",
        default=None,
        help="actuator model of the grammar designs (default: the evaluator's)",
    )
    args = parser.parse_args()
    config = get_profile(args.profile)
    models = [
        *real_models(args.actuator),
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
