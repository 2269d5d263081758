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

``--contact SPEC`` (repeatable) measures contact models other than the default: each SPEC
is ``default``, a contact model's name (``elliptic``, ``hard``, ``hard-noslip``:
``rgdsl.mjcf.CONTACT_MODELS``) or ``key=value`` settings joined by ``/``: ``cone=elliptic``,
``noslip=10``, ``impratio=10``, ``timeconst=0.00833`` (solref time constant, s), ``dampratio=1``,
``solimp=0.99:0.999`` (d0:dwidth, or all five values). Each SPEC gets its own rows, labelled
``actuator|SPEC``. ``--cost`` adds raw ``mujoco.rollout`` speed (1 thread, 64 × 256 steps of
random controls from the start pose, on each design's terrain) for every model, measured
interleaved in one process so that the ratios share the load.

``--pose-inertia`` measures how far the ``bullet`` motor's one approximation of the original's
gains reaches: the original's motor row scales with each DOF's effective inertia
1/(M⁻¹)ᵢᵢ at the *current* pose, every step; rgdsl uses the start pose's. For each design,
an episode on its terrain (``--profile``, each of ``--seeds``) is replayed and that inertia is
taken at every control step, as a ratio to the start pose's; it prints the median and the
5–95 % range over all hinge-steps, and the range of the per-hinge medians.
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


#: ContactConfig fields a --contact key sets, and how its text becomes a value
CONTACT_KEYS = {
    "cone": ("cone", str),
    "noslip": ("noslip_iterations", int),
    "impratio": ("impratio", float),
}


def contact_config(spec: str):
    """The ContactConfig a --contact SPEC stands for: ``default``, a contact model's name
    (rgdsl.mjcf.CONTACT_MODELS) or ``key=value`` settings over the default."""
    import dataclasses

    from rgdsl.diag import ConfigError
    from rgdsl.mjcf.contact import CONTACT_MODELS, ContactConfig

    if spec in ("", "default"):
        return ContactConfig()
    if spec in CONTACT_MODELS:
        return CONTACT_MODELS[spec]
    fields: dict[str, object] = {}
    solref = list(ContactConfig().solref)
    solimp = list(ContactConfig().solimp)
    for item in spec.split("/"):
        key, _, value = item.partition("=")
        if key in CONTACT_KEYS:
            name, kind = CONTACT_KEYS[key]
            fields[name] = kind(value)
        elif key == "timeconst":
            solref[0] = float(value)
        elif key == "dampratio":
            solref[1] = float(value)
        elif key == "solimp":
            values = [float(v) for v in value.split(":")]
            solimp[: len(values)] = values
        else:
            raise SystemExit(f"--contact {spec!r}: unknown key {key!r}")
    try:
        return dataclasses.replace(
            ContactConfig(), solref=tuple(solref), solimp=tuple(solimp), **fields
        )
    except ConfigError as err:
        raise SystemExit(f"--contact {spec!r}: {err}") from None


def split_label(label: str) -> tuple[str, str]:
    actuator, _, contact = label.partition("|")
    return actuator, contact or "default"


def rollout_speed(model, nsample: int = 64, nstep: int = 256) -> float:
    """Raw mujoco.rollout sim steps per second on 1 thread from the start pose."""
    import mujoco
    import mujoco.rollout

    from rgdsl.control import initial_state

    state = initial_state(model)
    rng = np.random.default_rng(0)
    control = np.repeat(rng.normal(0, 0.15, (nsample, nstep // 16, model.nu)), 16, axis=1)
    datas = [mujoco.MjData(model)]
    with mujoco.rollout.Rollout(nthread=0) as pool:
        t = time.perf_counter()
        pool.rollout(model, datas, state, control, nstep=nstep)
        return nsample * nstep / (time.perf_counter() - t)


def cost_table(labels: list[str], repeat: int) -> list[dict]:
    """Best-of-``repeat`` rollout speed of every (design, model), rounds interleaved."""
    from rgdsl.exec.evaluate import build_model

    models = {}
    for ref in REFERENCES[:3]:
        for label in labels:
            actuator, contact = split_label(label)
            models[ref.name, label] = build_model(
                robot_of(ref), ref.terrain, actuator=actuator, contact=contact_config(contact)
            )
    best = dict.fromkeys(models, 0.0)
    for _ in range(repeat):
        for key, model in models.items():
            best[key] = max(best[key], rollout_speed(model))
    return [{"design": d, "model": m, "steps_per_second": v} for (d, m), v in best.items()]


def robot_of(ref: Reference):
    from rgdsl.derive import replay, replay_indices
    from rgdsl.lang import load_grammar
    from rgdsl.robot import build_robot

    grammar = load_grammar("standard")
    indices = [int(x) for x in ref.indices.split(",")]
    return build_robot(replay(grammar, replay_indices(grammar, indices)))


def passive(ref: Reference, label: str, steps: int = 1000) -> tuple[np.ndarray, np.ndarray]:
    """Root (x, h) at the start and after ``steps`` steps with zero targets on flat ground."""
    import mujoco

    from rgdsl.exec.evaluate import build_model

    actuator, contact = split_label(label)
    model = build_model(robot_of(ref), "flat", actuator=actuator, contact=contact_config(contact))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    start = data.qpos[[0, 2]].copy()
    mujoco.mj_step(model, data, nstep=steps)
    return start, data.qpos[[0, 2]].copy()


def reward(job: tuple[int, str, str, int]) -> tuple[int, str, int, float | None, float]:
    """One paper-profile evaluation (run in a worker process, one MuJoCo thread)."""
    index, label, profile, seed = job
    from rgdsl.exec import evaluate

    ref = REFERENCES[index]
    actuator, contact = split_label(label)
    result = evaluate(
        robot_of(ref), terrain=ref.terrain, profile=profile, seed=seed, nthread=1,
        actuator=actuator, contact=contact_config(contact),
    )  # fmt: skip
    return index, label, seed, result.reward, result.wall_time


def pose_inertia(ref: Reference, profile: str, seed: int) -> dict:
    """Effective inertia 1/(M⁻¹)ᵢᵢ of every hinge along one MPPI episode of ``ref`` on its
    terrain, as a ratio to the start pose's (the gains the ``bullet`` motors use)."""
    import mujoco

    from rgdsl.control import initial_state
    from rgdsl.exec import evaluate
    from rgdsl.exec.evaluate import build_model

    robot = robot_of(ref)
    result = evaluate(robot, terrain=ref.terrain, profile=profile, seed=seed, nthread=1)
    model = build_model(robot, ref.terrain)
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(model), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    hinges = [
        int(model.jnt_dofadr[j])
        for j in range(model.njnt)
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
    ]
    start = 1.0 / model.dof_invweight0[hinges]
    eye, minv = np.eye(model.nv), np.empty((model.nv, model.nv))
    ratios = []
    for control in np.asarray(result.controls):
        data.ctrl[:] = control
        mujoco.mj_step(model, data, nstep=result.control_interval)
        mujoco.mj_solveM(model, data, minv, eye)
        ratios.append(1.0 / np.diag(minv)[hinges] / start)
    r = np.array(ratios)
    per_hinge = np.median(r, axis=0)
    return {
        "design": ref.name, "terrain": ref.terrain, "seed": seed, "reward": result.reward,
        "hinges": len(hinges), "median": float(np.median(r)),
        "p5": float(np.percentile(r, 5)), "p95": float(np.percentile(r, 95)),
        "hinge_median_min": float(per_hinge.min()), "hinge_median_max": float(per_hinge.max()),
    }  # fmt: skip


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
    parser.add_argument(
        "--contact",
        action="append",
        default=None,
        help="contact model to measure (repeatable; see the module docstring); default: the "
        "evaluator's",
    )
    parser.add_argument("--cost", action="store_true", help="also measure rollout speed")
    parser.add_argument("--cost-repeat", type=int, default=5)
    parser.add_argument("--skip-passive", action="store_true")
    parser.add_argument(
        "--pose-inertia",
        action="store_true",
        help="only measure the effective inertia along episodes (module docstring)",
    )
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    contacts = args.contact or ["default"]
    for spec in contacts:
        contact_config(spec)  # reject a bad SPEC before any run
    actuators = [
        a.strip() if spec == "default" else f"{a.strip()}|{spec}"
        for a in args.actuator.split(",")
        if a.strip()
        for spec in contacts
    ]
    t0 = time.perf_counter()
    out: dict = {"profile": args.profile, "seeds": seeds, "passive": [], "rewards": []}
    if args.pose_inertia:
        print(f"effective inertia along {args.profile}-profile episodes / the start pose's")
        print(f"{'design':18} {'seed':>4} {'reward':>6} {'median':>6} {'5-95 %':>11} "
              f"{'hinge medians':>13}")  # fmt: skip
        jobs = [(ref, args.profile, seed) for ref in REFERENCES if ref.reward for seed in seeds]
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            out["pose_inertia"] = list(pool.map(pose_inertia, *zip(*jobs, strict=True)))
        for r in out["pose_inertia"]:
            print(
                f"{r['design']:18} {r['seed']:4} {r['reward']:6.3f} {r['median']:6.2f} "
                f"{r['p5']:5.2f}-{r['p95']:5.2f} "
                f"{r['hinge_median_min']:6.2f}-{r['hinge_median_max']:5.2f}"
            )
        if args.json:
            with open(args.json, "w") as fh:
                json.dump(out, fh, indent=1)
        return

    if args.cost:
        print(f"cost: mujoco.rollout steps/s, 1 thread, best of {args.cost_repeat}, interleaved")
        out["cost"] = cost_table(actuators, args.cost_repeat)
        base = {
            r["design"]: r["steps_per_second"] for r in out["cost"] if r["model"] == actuators[0]
        }
        for r in out["cost"]:
            r["ratio_to_first"] = base[r["design"]] / r["steps_per_second"]
            print(f"{r['design']:18} {r['model']:40} {r['steps_per_second']:9.0f} "
                  f"{r['ratio_to_first']:5.2f}x per step")  # fmt: skip
    print("passive: root (x, h) in m, 1000 steps at zero targets on flat ground")
    print(
        f"{'design':18} {'actuator':10} {'start':>16} {'settled':>16} {'original':>16} "
        f"{'|d| mm':>7}"
    )
    for ref in REFERENCES if not args.skip_passive else ():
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
