"""Does rgdsl score the original's designs as the original does?

For every design in ``../shared/reference/original-measurements.md`` this prints, next to the
original's own figure:

- **rewards**: the paper-profile MPPI reward on the design's terrain over several seeds
  (mean, min–max) and the deviation of the mean from the original's seed-0 reward;
- **passive**: the root position (x forward, h height) at the start and after 1000 sim steps
  with every joint target held at 0 on flat ground, and the distance to the original's.

Each actuator model named with ``--actuator`` gets its own rows. The original's figures are
copied here from that file (they are measurements of the original, not of rgdsl). Results
also go to ``--json`` for docs/fidelity.md.

Run: ``.venv/bin/python benchmarks/bench_fidelity.py [--profile paper] [--seeds 0,1,2]
[--actuator bullet,servo,constraint,clutch] [-j 2] [--json out.json]``; ``--passive-only``
skips the MPPI runs.
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from rgdsl.control.profiles import PROFILES


@dataclass(frozen=True)
class Reference:
    name: str
    terrain: str
    indices: str
    reward: float | None  # the original's seed-0 paper-profile reward on `terrain`
    start: tuple[float, float]  # the original's root (x, h) at the start pose
    settled: tuple[float, float]  # ... after 1000 steps with zero targets, flat ground


#: original-measurements.md §1 and §2 (the original RoboGrammar, Bullet, seed 0)
REFERENCES = (
    Reference(
        "README Flat",
        "flat",
        "0,12,7,1,12,3,10,1,3,1,12,12,1,3,10,2,16,8,1,3,12,4,1,3,2,12,18,9,18,8,5,5,1,12,6,3",
        5.713,
        (-0.1200, 0.1642),
        (-0.1030, 0.0665),
    ),
    Reference(
        "README FrozenLake",
        "frozen_lake",
        "0,1,1,1,6,7,10,11,13,2,4,3,4,16,8,14,4,8,3,15,15,5,3,9,8",
        5.132,
        (-0.1200, 0.0452),
        (-0.1200, 0.0450),
    ),
    Reference(
        "README Ridged",
        "ridged",
        "0,7,1,13,1,2,16,12,13,6,4,19,4,17,5,3,2,16,4,5,18,9,8,9,9,8",
        5.100,
        (-0.1200, 0.1209),
        (-0.1096, 0.0618),
    ),
    Reference(
        "mcts_iter1",
        "flat",
        "0,2,1,4,3,13,18,6,10,15,7,5,9,9",
        None,
        (-0.1750, 0.1642),
        (-0.2485, 0.1422),
    ),
)


def robot_of(ref: Reference):
    from rgdsl.derive import replay, replay_indices
    from rgdsl.lang import load_grammar
    from rgdsl.robot import build_robot

    grammar = load_grammar("standard")
    indices = [int(x) for x in ref.indices.split(",")]
    return build_robot(replay(grammar, replay_indices(grammar, indices)))


def passive(ref: Reference, actuator: str, steps: int = 1000) -> tuple[np.ndarray, np.ndarray]:
    """Root (x, h) at the start and after ``steps`` steps with zero targets on flat ground."""
    import mujoco

    from rgdsl.exec.evaluate import build_model

    model = build_model(robot_of(ref), "flat", actuator=actuator)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    start = data.qpos[[0, 2]].copy()
    mujoco.mj_step(model, data, nstep=steps)
    return start, data.qpos[[0, 2]].copy()


def reward(job: tuple[int, str, str, int]) -> tuple[int, str, int, float | None, float]:
    """One paper-profile evaluation (run in a worker process, one MuJoCo thread)."""
    index, actuator, profile, seed = job
    from rgdsl.exec import evaluate

    ref = REFERENCES[index]
    result = evaluate(
        robot_of(ref), terrain=ref.terrain, profile=profile, seed=seed, nthread=1,
        actuator=actuator,
    )  # fmt: skip
    return index, actuator, seed, result.reward, result.wall_time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="paper", choices=list(PROFILES))
    parser.add_argument("--seeds", default="0,1,2")
    parser.add_argument(
        "--actuator",
        default="bullet",
        help="comma-separated models (bullet, servo, constraint, clutch)",
    )
    parser.add_argument("-j", "--jobs", type=int, default=2, help="evaluations in parallel")
    parser.add_argument("--json", default=None, help="write every number here")
    parser.add_argument("--passive-only", action="store_true")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    actuators = [a.strip() for a in args.actuator.split(",") if a.strip()]
    t0 = time.perf_counter()
    out: dict = {"profile": args.profile, "seeds": seeds, "passive": [], "rewards": []}

    print("passive: root (x, h) in m, 1000 steps at zero targets on flat ground")
    print(
        f"{'design':18} {'actuator':10} {'start':>16} {'settled':>16} {'original':>16} "
        f"{'|d| mm':>7}"
    )
    for ref in REFERENCES:
        for act in actuators:
            start, end = passive(ref, act)
            dist = 1000 * np.abs(end - np.array(ref.settled))
            out["passive"].append(
                {"design": ref.name, "actuator": act, "start": start.tolist(),
                 "settled": end.tolist(), "original": list(ref.settled),
                 "original_start": list(ref.start), "error_mm": dist.tolist()}
            )  # fmt: skip
            print(
                f"{ref.name:18} {act:10} {start[0]:7.4f},{start[1]:7.4f}  "
                f"{end[0]:7.4f},{end[1]:7.4f}  {ref.settled[0]:7.4f},{ref.settled[1]:7.4f} "
                f"{dist.max():7.1f}"
            )
    if not args.passive_only:
        jobs = [  # seed-major, so an interrupted run still has every design's first seeds
            (i, act, args.profile, seed)
            for seed in seeds
            for i, ref in enumerate(REFERENCES)
            if ref.reward is not None
            for act in actuators
        ]
        done = []
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            for row in pool.map(reward, jobs):
                done.append(row)
                name = REFERENCES[row[0]].name
                print(f"  {name} {row[1]} seed {row[2]}: {row[3]} ({row[4]:.0f} s)", flush=True)
        print(f"\nrewards: {args.profile} profile, seeds {args.seeds}, on each design's terrain")
        print(f"{'design':18} {'terrain':12} {'actuator':10} {'mean':>6} {'min-max':>13} "
              f"{'original':>8} {'dev':>7}")  # fmt: skip
        for i, ref in enumerate(REFERENCES):
            for act in actuators:
                rows = [r for r in done if r[0] == i and r[1] == act]
                if not rows:
                    continue
                values = [r[3] for r in rows]
                valid = [v for v in values if v is not None]
                mean = float(np.mean(valid)) if valid else float("nan")
                dev = 100.0 * (mean / ref.reward - 1.0) if ref.reward else float("nan")
                out["rewards"].append(
                    {"design": ref.name, "terrain": ref.terrain, "actuator": act,
                     "seeds": [r[2] for r in rows], "rewards": values, "mean": mean,
                     "original": ref.reward, "deviation_percent": dev,
                     "cpu_seconds": [r[4] for r in rows]}
                )  # fmt: skip
                span = f"{min(valid):.3f}-{max(valid):.3f}" if valid else "invalid"
                print(
                    f"{ref.name:18} {ref.terrain:12} {act:10} {mean:6.3f} {span:>13} "
                    f"{ref.reward:8.3f} {dev:+6.1f}%"
                )
    out["wall_seconds"] = time.perf_counter() - t0
    print(f"\nrun time {out['wall_seconds']:.0f} s")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
