"""RoboGrammar's MPPI controller, with every rollout in MuJoCo's C thread pool.

The algorithm is the original's (``docs/compatibility.md`` §4.2):

- **update(K)**: draw K input sequences (:mod:`rgdsl.control.sampler`) with seeds
  ``seed + k``, roll each out for H control steps from the main sim's state, score each with
  Σ_j γ^j Σ_s r, weight them ``w_k = exp(κ (R_k − max R))`` and replace the plan by
  Σ w_k U_k / Σ w_k (the full sequences, not the perturbations); then ``seed += K``.
- **episode**: one warm-up update with ``first_samples``, then T times: update with
  ``samples``, apply a = U[:, 0] to the main sim for ``interval`` steps, append a to the
  history, shift the plan left and zero-fill its last column.
- **result**: the mean of the T·interval per-step main-sim rewards; above ``result_bound``,
  or after any divergence, the episode is invalid (``ControlResult.valid`` False with a
  reason). Nothing here raises for a diverging sim.
- **early stop** (optional, :mod:`rgdsl.control.early_stop`): after each control step a stop rule
  may end the episode when its running mean reward is below a bar; the result is the mean over
  the steps run, marked ``stopped_at``. Without a rule nothing is computed or changed.

Where this differs from the original: the sample sims are not kept in lock-step with the
main sim; each update restarts every rollout from the main sim's exact state and warm start,
which is the same thing for a deterministic simulator and needs no ``advance`` rollouts.
A sample that diverges gets weight 0 (the original would have propagated NaN).
"""

from __future__ import annotations

import dataclasses
import time
from typing import TYPE_CHECKING

import numpy as np

from rgdsl.control.config import MPPIConfig
from rgdsl.control.early_stop import StopRule
from rgdsl.control.protocol import ControlResult, ProgressFn
from rgdsl.control.reward import StateLayout, step_rewards
from rgdsl.control.rollout import SampleRollouts, diverged_rows
from rgdsl.control.sampler import sample_sequences
from rgdsl.diag import ConfigError

if TYPE_CHECKING:
    import mujoco

__all__ = ["MPPI", "MPPIController", "check_timestep", "mppi_weights", "run_episode"]

_DIVERGENCE_WARNINGS = ("mjWARN_BADQACC", "mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADCTRL")


def check_timestep(model: mujoco.MjModel, config: MPPIConfig) -> None:
    """The model's timestep must be the config's dt (a wrong model must not run silently)."""
    if not np.isclose(model.opt.timestep, config.dt, rtol=1e-9, atol=0.0):
        raise ConfigError(
            f"the model's timestep is {model.opt.timestep!r} s but the MPPI config expects "
            f"dt = {config.dt!r} s; build the model with that timestep or set dt to match."
        )


def mppi_weights(returns: np.ndarray, kappa: float) -> np.ndarray:
    """``exp(κ (R − max R))`` over the finite returns; −inf returns get weight 0."""
    finite = np.isfinite(returns)
    weights = np.zeros_like(returns)
    if finite.any():
        best = returns[finite].max()
        weights[finite] = np.exp(kappa * (returns[finite] - best))
    return weights


class MPPI:
    """The optimiser's state between updates: plan, history and seed.

    Parameters
    ----------
    nu : int
        Number of actuators.
    config : MPPIConfig
    rollouts : SampleRollouts
        Runs and scores the samples (any object with the same ``returns`` method works, e.g.
        a slow reference in tests).
    """

    def __init__(self, nu: int, config: MPPIConfig, rollouts: SampleRollouts) -> None:
        self.config = config
        self.rollouts = rollouts
        #: (nu, H) current optimum, used as the warm start of the next update
        self.plan = np.zeros((nu, config.horizon))
        #: (nu, H) the last H inputs the main sim applied, oldest first
        self.history = np.zeros((nu, config.horizon))
        self.seed = int(config.seed)
        self.timings = {"sample": 0.0, "rollout": 0.0}
        self.diverged = 0

    def update(self, state: np.ndarray, warmstart: np.ndarray, nsample: int) -> bool:
        """One MPPI update from ``state``; False (plan unchanged) if every sample diverged."""
        t0 = time.perf_counter()
        seqs = sample_sequences(
            self.plan, self.history, seed=self.seed, nsample=nsample, config=self.config
        )
        t1 = time.perf_counter()
        scored = self.rollouts.returns(state, warmstart, seqs)
        t2 = time.perf_counter()
        self.timings["sample"] += t1 - t0
        self.timings["rollout"] += t2 - t1
        self.diverged += int(scored.diverged.sum())
        self.seed += nsample
        weights = mppi_weights(scored.returns, self.config.kappa)
        total = weights.sum()
        if not total > 0:
            return False
        self.plan = np.einsum("k,kuh->uh", weights, seqs) / total
        return True

    def advance(self) -> np.ndarray:
        """Take the plan's first input; shift history and plan (zero-filling the plan)."""
        action = self.plan[:, 0].copy()
        self.history = np.concatenate([self.history[:, 1:], action[:, None]], axis=1)
        self.plan = np.concatenate([self.plan[:, 1:], np.zeros_like(action)[:, None]], axis=1)
        return action


class _MainSim:
    """The episode's own simulation, stepped with ``mj_step`` (one call per sim step)."""

    def __init__(self, model: mujoco.MjModel, initial_state: np.ndarray) -> None:
        import mujoco

        self._mj = mujoco
        self.model = model
        self.data = mujoco.MjData(model)
        self.spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        mujoco.mj_setState(model, self.data, np.asarray(initial_state, float), self.spec)
        self.state = np.empty(mujoco.mj_stateSize(model, self.spec))
        mujoco.mj_getState(model, self.data, self.state, self.spec)
        self._warnings = [int(getattr(mujoco.mjtWarning, w)) for w in _DIVERGENCE_WARNINGS]

    def warmstart(self) -> np.ndarray:
        return self.data.qacc_warmstart.copy()

    def apply(self, action: np.ndarray, nstep: int, out: np.ndarray) -> bool:
        """Hold ``action`` for ``nstep`` steps, writing each state to ``out``; False on a
        MuJoCo divergence warning."""
        mj, m, d = self._mj, self.model, self.data
        d.ctrl[:] = action
        for s in range(nstep):
            mj.mj_step(m, d)
            mj.mj_getState(m, d, out[s], self.spec)
        self.state[:] = out[nstep - 1]
        return not any(d.warning[w].number for w in self._warnings)


def run_episode(
    model: mujoco.MjModel,
    initial_state: np.ndarray,
    config: MPPIConfig,
    *,
    progress: ProgressFn | None = None,
    rollouts: SampleRollouts | None = None,
    stop: StopRule | None = None,
) -> ControlResult:
    """Optimise one episode with MPPI (see the module docstring).

    Parameters
    ----------
    model : mujoco.MjModel
        A robot with one free root joint and ``nu`` actuators; ``opt.timestep`` = dt.
    initial_state : ndarray, shape (nstate,)
        ``mjSTATE_FULLPHYSICS`` start state.
    config : MPPIConfig
    progress : callable, optional
        ``progress(done, total)`` after each control step.
    rollouts : SampleRollouts, optional
        Reuse a pool (or inject a reference implementation); closed only if created here.
    stop : StopRule, optional
        End the episode early once its running mean reward falls below the rule's bar
        (:mod:`rgdsl.control.early_stop`); the result is valid, scored over the steps run, with
        ``stopped_at`` set. Without one (or if it never fires) the episode is unchanged.

    Returns
    -------
    ControlResult
    """
    check_timestep(model, config)
    start = time.perf_counter()
    own = rollouts is None
    pool = rollouts or SampleRollouts(model, config, config.resolved_nthread())
    try:
        return _episode(model, initial_state, config, pool, progress, start, stop)
    finally:
        if own:
            pool.close()


def _episode(
    model: mujoco.MjModel,
    initial_state: np.ndarray,
    config: MPPIConfig,
    pool: SampleRollouts,
    progress: ProgressFn | None,
    start: float,
    stop: StopRule | None = None,
) -> ControlResult:
    import mujoco

    layout = StateLayout.from_model(model)
    main = _MainSim(model, initial_state)
    mppi = MPPI(model.nu, config, pool)
    nsim = config.episode * config.interval
    states = np.empty((nsim, layout.nstate))
    controls = np.zeros((config.episode, model.nu))
    main_s = 0.0
    done, reason = 0, ""
    stopped_at: int | None = None
    earned = 0.0  # the main sim's reward so far (only kept for a stop rule)
    try:
        if not mppi.update(main.state, main.warmstart(), config.first_samples):
            reason = "every rollout of the warm-up update diverged"
        for j in range(config.episode if not reason else 0):
            if not mppi.update(main.state, main.warmstart(), config.samples):
                reason = f"every rollout diverged at control step {j}"
                break
            controls[j] = mppi.advance()
            t0 = time.perf_counter()
            block = states[j * config.interval : (j + 1) * config.interval]
            t_before = float(main.state[layout.time])
            ok = main.apply(controls[j], config.interval, block)
            main_s += time.perf_counter() - t0
            done = j + 1
            if not ok or diverged_rows(block[None], t_before, layout, config)[0]:
                reason = f"the simulation diverged at control step {j}"
                break
            if progress is not None:
                progress(done, config.episode)
            if stop is not None and done < config.episode:
                with np.errstate(invalid="ignore", over="ignore"):
                    earned += float(step_rewards(block, layout, config).sum())
                if stop.stops(done, earned / (done * config.interval)):
                    stopped_at = done
                    break
    except mujoco.FatalError as err:  # pragma: no cover - MuJoCo aborts only on corrupt models
        reason = f"MuJoCo failed: {err}"
    t0 = time.perf_counter()
    with np.errstate(invalid="ignore", over="ignore"):
        rewards = step_rewards(states[: done * config.interval], layout, config)
        mean = float(rewards.mean()) if len(rewards) else float("nan")
    score_s = time.perf_counter() - t0
    if not reason and not np.isfinite(mean):
        reason = "the mean reward is not finite"
    if not reason and mean > config.result_bound:
        reason = (
            f"the mean reward {mean:.3f} is above result_bound {config.result_bound} "
            f"(treated as a simulator exploit, as in the original)"
        )
    total = time.perf_counter() - start
    return ControlResult(
        rewards=rewards,
        mean_reward=mean if not reason else float("nan"),
        controls=controls[:done],
        valid=not reason,
        reason=reason,
        sim_steps=pool.steps + done * config.interval,
        timings={
            **mppi.timings,
            "sim": float(getattr(pool, "sim_seconds", 0.0)),
            "main": main_s,
            "score": score_s,
            "total": total,
        },
        diverged_samples=mppi.diverged,
        control_interval=config.interval,
        stopped_at=stopped_at if not reason else None,
    )


class MPPIController:
    """The ``mppi`` entry in ``rgdsl.controllers``: :func:`run_episode` behind the protocol."""

    name = "mppi"
    Config = MPPIConfig

    def optimise(
        self,
        model: mujoco.MjModel,
        initial_state: np.ndarray,
        *,
        config: MPPIConfig,
        seed: int,
        progress: ProgressFn | None = None,
        stop: StopRule | None = None,
    ) -> ControlResult:
        """Run one MPPI episode; ``seed`` replaces ``config.seed``; ``stop`` may end it early."""
        config = dataclasses.replace(config, seed=int(seed))
        return run_episode(model, initial_state, config, progress=progress, stop=stop)
