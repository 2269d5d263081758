"""Where an evaluation's time goes, and what candidate physics cuts would buy and cost.

For the original's three README designs (``bench_fidelity.REFERENCES``), each on its own
terrain, one thread:

1. **Split** of one evaluation (``--profile``, seed 0): CPU seconds in total, inside
   MuJoCo's rollouts (``sim``), and the rest (sampling, the main simulation, scoring).
2. **Physics profile**: the episode's own controls replayed (zero-order hold, as the main
   simulation steps them) with MuJoCo's timers on (a C clock as ``mjcb_time``): the share of
   each stage of ``mj_step`` (kinematics, inertia, collision broad/narrow phase, making and
   projecting constraints, the solver, ...), and per step the contacts, constraint rows and
   solver iterations.
3. **Candidate cuts** (``--cuts``), none of them a default: each changes the compiled
   model's options or collision filter and is measured on

   - speed: µs per step on that replay (the same controls, so the same motion up to where the
     change moves it) against the baseline's, and the CPU seconds of a real evaluation;
     ``nan`` where the replay diverged (MuJoCo then resets the simulation and its timers);
   - reward: an evaluation at ``--reward-profile`` (``quick`` by default, a probe) over
     ``--seeds``, against the baseline with the same seeds; the fidelity benchmark's
     paper-profile figures are the final word for any cut that is adopted.

Cuts: ``iter5`` (solver iteration cap, MuJoCo's default 100; Newton needs 3-8 here),
``tol1e-4`` (tolerance, default 1e-8), ``lstol0.1`` (line-search tolerance, default 0.01),
``cg`` (conjugate gradient instead of Newton), ``pgs``, ``noself`` (no robot-robot contacts; NOT the
original's semantics, which collide every non-adjacent pair of links: measured only to size
that cost), ``nowarm`` (no solver warm start, a sanity check that warm starting pays),
``plane`` (the terrain's floor slab, a box, as a plane at its top: a terrain change).

Run (a few minutes at the quick profile; ``--profile paper`` for the issue's figure):

    nice -n 10 .venv/bin/python benchmarks/bench_eval_profile.py [--profile paper] \\
        [--designs flat] [--cuts iter20,tol1e-6,cg] [--seeds 0,1]
"""

from __future__ import annotations

import argparse
import ctypes
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_fidelity import REFERENCES, robot_of

from rgdsl.control.protocol import get_controller
from rgdsl.control.rollout import initial_state
from rgdsl.exec.evaluate import build_model, resolve_config

#: the stages of mj_step reported, in the order they run
STAGES = (
    ("kinematics", mujoco.mjtTimer.mjTIMER_POS_KINEMATICS),
    ("inertia", mujoco.mjtTimer.mjTIMER_POS_INERTIA),
    ("coll.broad", mujoco.mjtTimer.mjTIMER_COL_BROAD),
    ("coll.narrow", mujoco.mjtTimer.mjTIMER_COL_NARROW),
    ("make constr", mujoco.mjtTimer.mjTIMER_POS_MAKE),
    ("project", mujoco.mjtTimer.mjTIMER_POS_PROJECT),
    ("velocity", mujoco.mjtTimer.mjTIMER_VELOCITY),
    ("actuation", mujoco.mjtTimer.mjTIMER_ACTUATION),
    ("solver", mujoco.mjtTimer.mjTIMER_CONSTRAINT),
    ("advance", mujoco.mjtTimer.mjTIMER_ADVANCE),
)

DESIGNS = {"flat": 0, "frozen_lake": 1, "ridged": 2}


def _nself(model: mujoco.MjModel) -> None:
    """Robot geoms keep colliding with the terrain, never with each other: with robot
    (contype 1, conaffinity 1) and terrain (2, 1), a robot conaffinity of 0 leaves only the
    terrain's side of the filter, ``robot.contype & terrain.conaffinity``."""
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != 0:
            model.geom_conaffinity[g] = 0


def _set(**options: Any) -> Callable[[mujoco.MjModel], None]:
    def apply(model: mujoco.MjModel) -> None:
        for k, v in options.items():
            setattr(model.opt, k, v)

    return apply


def _nowarm(model: mujoco.MjModel) -> None:
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_WARMSTART


CUTS: dict[str, Callable[[mujoco.MjModel], None]] = {
    "iter5": _set(iterations=5),
    "tol1e-4": _set(tolerance=1e-4),
    "lstol0.1": _set(ls_tolerance=0.1),
    "cg": _set(solver=mujoco.mjtSolver.mjSOL_CG),
    "pgs": _set(solver=mujoco.mjtSolver.mjSOL_PGS),
    "noself": _nself,
    "nowarm": _nowarm,
    "plane": lambda model: None,  # built by model_of: the floor slab becomes a plane
}


def install_c_clock() -> None:
    """MuJoCo's timers need ``mjcb_time``; a Python callback would dwarf what it measures,
    so a two-line C clock is compiled once into a temporary folder. It reads the thread's
    CPU time (µs), not the wall clock: on a shared machine a preempted step would otherwise
    count the other programs' time."""
    folder = Path(tempfile.mkdtemp(prefix="rgdsl-clock-"))
    src, lib = folder / "clock.c", folder / "libclock.so"
    src.write_text(
        "#include <time.h>\n"
        "double rg_clock_us(void) { struct timespec t; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);"
        " return t.tv_sec * 1e6 + t.tv_nsec * 1e-3; }\n"
    )
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-o", str(lib), str(src)], check=True)
    clock = ctypes.CDLL(str(lib)).rg_clock_us
    clock.restype = ctypes.c_double
    mujoco.set_mjcb_time(clock)


def _plane_floor(index: int) -> mujoco.MjModel:
    """The terrain's floor slab as a plane at the slab's top (capsule-plane contacts are
    cheaper than capsule-box ones); every other geom as it was."""
    from rgdsl.mjcf.compile import compile_spec
    from rgdsl.mjcf.emit import emit
    from rgdsl.mjcf.names import terrain_geom_name
    from rgdsl.terrain import load_terrain

    ref = REFERENCES[index]
    spec, _, _ = emit(robot_of(ref), load_terrain(ref.terrain))
    floor = spec.geom(terrain_geom_name("floor"))
    top = floor.pos[2] + floor.size[2]
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.pos = (floor.pos[0], floor.pos[1], top)
    floor.size = (floor.size[0], floor.size[1], 1.0)
    return compile_spec(spec)


def model_of(index: int, cut: str | None) -> mujoco.MjModel:
    if cut == "plane":
        return _plane_floor(index)
    ref = REFERENCES[index]
    model = build_model(robot_of(ref), ref.terrain)
    if cut is not None:
        CUTS[cut](model)
    return model


def evaluate(index: int, cut: str | None, profile: str, seed: int) -> dict[str, Any]:
    """One evaluation as ``rgdsl.exec.evaluate`` runs it, on a model with ``cut`` applied."""
    ref = REFERENCES[index]
    model = model_of(index, cut)
    config = resolve_config(profile, {}, terrain=ref.terrain, seed=seed, nthread=1)
    cpu = time.process_time()
    out = get_controller("mppi").optimise(model, initial_state(model), config=config, seed=seed)
    return {
        "reward": float(out.mean_reward) if out.valid else float("nan"),
        "cpu": time.process_time() - cpu,
        "sim": out.timings["sim"],
        "total": out.timings["total"],
        "controls": out.controls,
        "interval": out.control_interval,
    }


def replay(model: mujoco.MjModel, controls: np.ndarray, interval: int) -> dict[str, Any]:
    """The controls held for ``interval`` steps each, with the timers on."""
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(model), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    mujoco.mj_forward(model, data)
    for i in range(mujoco.mjtTimer.mjNTIMER):
        data.timer[i].duration, data.timer[i].number = 0.0, 0
    ncon = nefc = niter = 0
    steps = 0
    diverged = False
    for u in controls:
        data.ctrl[:] = u
        for _ in range(interval):
            before = data.time
            mujoco.mj_step(model, data)
            # MuJoCo resets a diverged simulation (its timers too): time goes back to 0
            diverged |= data.time <= before
            ncon += data.ncon
            nefc += data.nefc
            niter += int(data.solver_niter[0])
            steps += 1
    step = data.timer[mujoco.mjtTimer.mjTIMER_STEP].duration
    if diverged:
        return {
            "us_per_step": float("nan"),
            "shares": {},
            "ncon": 0.0,
            "nefc": 0.0,
            "niter": float("nan"),
            "x": float("nan"),
            "diverged": True,
        }
    return {
        "us_per_step": step / steps,
        "shares": {name: data.timer[t].duration / step for name, t in STAGES},
        "ncon": ncon / steps,
        "nefc": nefc / steps,
        "niter": niter / steps,
        "x": float(data.qpos[0]),
        "diverged": False,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="quick", choices=["paper", "quick", "tiny"])
    parser.add_argument("--reward-profile", default="quick", choices=["paper", "quick", "tiny"])
    parser.add_argument("--designs", default="flat,frozen_lake,ridged")
    parser.add_argument("--cuts", default=",".join(CUTS), help="'' for none")
    parser.add_argument("--seeds", default="0,1")
    parser.add_argument("--repeat", type=int, default=3, help="replays per model (min taken)")
    args = parser.parse_args(argv)
    designs = [DESIGNS[d.strip()] for d in args.designs.split(",") if d.strip()]
    cuts = [c.strip() for c in args.cuts.split(",") if c.strip()]
    for c in cuts:
        if c not in CUTS:
            parser.error(f"unknown cut {c!r}; known: {', '.join(CUTS)}")
    seeds = [int(s) for s in args.seeds.split(",")]
    install_c_clock()
    load0 = os.getloadavg()[0]

    base: dict[int, dict[str, Any]] = {}
    print(f"1. one {args.profile}-profile evaluation, seed 0, 1 thread (CPU seconds)")
    print(f"{'design':20}{'reward':>8}{'CPU s':>8}{'in rollouts':>13}{'rest':>7}")
    for i in designs:
        r = evaluate(i, None, args.profile, 0)
        base[i] = r
        rest = r["total"] - r["sim"]
        print(
            f"{REFERENCES[i].name:20}{r['reward']:>8.3f}{r['cpu']:>8.1f}"
            f"{r['sim'] / r['total']:>12.0%}{rest / r['total']:>7.0%}"
        )

    print("\n2. mj_step by stage: the episode's controls replayed, MuJoCo's timers")
    head = f"{'design':20}{'µs/step':>8}" + "".join(f"{n:>12}" for n, _ in STAGES)
    print(head + f"{'contacts':>9}{'rows':>6}{'iters':>6}")
    profiles: dict[int, dict[str, Any]] = {}
    for i in designs:
        runs = [
            replay(model_of(i, None), base[i]["controls"], base[i]["interval"])
            for _ in range(args.repeat)
        ]
        p = min(runs, key=lambda r: r["us_per_step"])
        profiles[i] = p
        print(
            f"{REFERENCES[i].name:20}{p['us_per_step']:>8.1f}"
            + "".join(f"{p['shares'][n]:>12.0%}" for n, _ in STAGES)
            + f"{p['ncon']:>9.1f}{p['nefc']:>6.1f}{p['niter']:>6.2f}"
        )

    if cuts:
        print(
            f"\n3. candidate cuts: replay speed (same controls) and {args.reward_profile}-profile "
            f"reward over seeds {seeds}, against the baseline"
        )
        print(
            f"{'design':20}{'cut':>9}{'µs/step':>9}{'speed':>7}{'iters':>7}{'eval CPU':>10}"
            f"{'reward':>8}{'base':>8}{'Δ reward':>10}{'max |Δ|':>9}"
        )
        for i in designs:
            ref_rewards = [evaluate(i, None, args.reward_profile, s) for s in seeds]
            base_cpu = float(np.mean([r["cpu"] for r in ref_rewards]))
            base_reward = [r["reward"] for r in ref_rewards]
            print(
                f"{REFERENCES[i].name:20}{'baseline':>9}{profiles[i]['us_per_step']:>9.1f}"
                f"{1.0:>6.2f}x{profiles[i]['niter']:>7.2f}{base_cpu:>9.1f}s"
                f"{np.mean(base_reward):>8.3f}{'':>8}{'':>10}{'':>9}"
            )
            for cut in cuts:
                model = model_of(i, cut)
                runs = [
                    replay(model, base[i]["controls"], base[i]["interval"])
                    for _ in range(args.repeat)
                ]
                p = min(runs, key=lambda r: r["us_per_step"])
                rs = [evaluate(i, cut, args.reward_profile, s) for s in seeds]
                rewards = [r["reward"] for r in rs]
                delta = np.array(rewards) - np.array(base_reward)
                print(
                    f"{'':20}{cut:>9}{p['us_per_step']:>9.1f}"
                    f"{profiles[i]['us_per_step'] / p['us_per_step']:>6.2f}x{p['niter']:>7.2f}"
                    f"{np.mean([r['cpu'] for r in rs]):>9.1f}s{np.mean(rewards):>8.3f}"
                    f"{np.mean(base_reward):>8.3f}{np.mean(delta):>+10.3f}"
                    f"{np.max(np.abs(delta)):>9.3f}",
                    flush=True,
                )
    load1 = os.getloadavg()[0]
    print(f"\nload average {load0:.1f} at the start, {load1:.1f} at the end, {os.cpu_count()} CPUs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
