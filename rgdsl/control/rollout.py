"""Batched MPPI rollouts in MuJoCo's C thread pool, scored with numpy.

One :class:`SampleRollouts` lives for a whole episode: it owns a persistent
``mujoco.rollout.Rollout`` pool, one ``MjData`` per thread and preallocated control / state
buffers per sample count, so an update costs one C call plus a few vectorised numpy passes
(expanding each control column ``interval`` times, the reward of every returned state, the
discounted sums). Every sample starts from the main sim's state *and* its solver warm start,
so a sample that applies the main sim's inputs reproduces the main sim bit for bit, and
rollouts do not depend on the thread count or on which thread ran them.

A sample *diverges* when any of its states is non-finite, its sim time stops advancing by dt
per step (MuJoCo resets or freezes a diverged rollout) or the root moves faster than
``max_speed``; its return is then −inf, so it gets weight 0.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from rgdsl.control.reward import StateLayout, step_rewards

if TYPE_CHECKING:
    import mujoco

    from rgdsl.control.config import MPPIConfig

__all__ = [
    "RolloutReturns",
    "SampleRollouts",
    "discounted_returns",
    "diverged_rows",
    "initial_state",
    "score_states",
]


@dataclass
class RolloutReturns:
    """What one batch of rollouts produced.

    Attributes
    ----------
    returns : ndarray, shape (K,)
        Discounted return of each sample; −inf where it diverged.
    diverged : ndarray of bool, shape (K,)
    """

    returns: np.ndarray
    diverged: np.ndarray


def diverged_rows(
    states: np.ndarray, t0: float, layout: StateLayout, config: MPPIConfig
) -> np.ndarray:
    """Which of the (K, nstep, nstate) trajectories blew up (see the module docstring)."""
    finite = np.isfinite(states).all(axis=(1, 2))
    nstep = states.shape[1]
    expected = t0 + config.dt * np.arange(1, nstep + 1)
    on_time = (np.abs(states[:, :, layout.time] - expected) < 0.5 * config.dt).all(axis=1)
    v = states[:, :, layout.vel : layout.vel + 3]
    with np.errstate(invalid="ignore", over="ignore"):
        slow = (np.einsum("ksi,ksi->ks", v, v) <= config.max_speed**2).all(axis=1)
    return ~(finite & on_time & slow)


def discounted_returns(rewards: np.ndarray, config: MPPIConfig) -> np.ndarray:
    """Σ_j γ^j Σ_s r[j·interval + s] for each row of a (K, H·interval) reward array."""
    nsample = rewards.shape[0]
    per_control = rewards.reshape(nsample, -1, config.interval).sum(axis=2)
    gamma = config.discount ** np.arange(per_control.shape[1])
    return per_control @ gamma


class SampleRollouts:
    """Reusable batched rollouts of one model (see the module docstring).

    Parameters
    ----------
    model : mujoco.MjModel
    config : MPPIConfig
    nthread : int
        Threads of the pool; 1 runs on the calling thread.
    """

    #: most samples per C call; bounds the (K, H·interval, nstate) state buffer
    max_batch = 128

    def __init__(self, model: mujoco.MjModel, config: MPPIConfig, nthread: int) -> None:
        import mujoco
        import mujoco.rollout

        self.model = model
        self.config = config
        self.layout = StateLayout.from_model(model)
        self.nthread = max(1, int(nthread))
        self._pool = mujoco.rollout.Rollout(nthread=self.nthread if self.nthread > 1 else 0)
        self._datas = [mujoco.MjData(model) for _ in range(self.nthread)]
        self._buffers: dict[int, tuple[np.ndarray, ...]] = {}
        self.nstep = config.horizon * config.interval
        self.steps = 0
        #: seconds spent inside MuJoCo's rollout call (the floor the rest is overhead on)
        self.sim_seconds = 0.0

    def close(self) -> None:
        """Stop the thread pool (also done by the context manager)."""
        if self._pool is not None:
            self._pool.close()
            self._pool = None

    def __enter__(self) -> SampleRollouts:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _buffers_for(self, nsample: int) -> tuple[np.ndarray, ...]:
        if nsample not in self._buffers:
            m, n = self.model, self.nstep
            self._buffers[nsample] = (
                np.empty((nsample, self.layout.nstate)),  # initial states
                np.empty((nsample, m.nv)),  # warm starts
                np.empty((nsample, n, m.nu)),  # controls
                np.empty((nsample, n, self.layout.nstate)),  # states
                np.empty((nsample, n, m.nsensordata)),  # sensordata
            )
        return self._buffers[nsample]

    def states(
        self, initial_state: np.ndarray, warmstart: np.ndarray, sequences: np.ndarray
    ) -> np.ndarray:
        """Roll every sequence out from one state.

        Parameters
        ----------
        initial_state : ndarray, shape (nstate,)
            FULLPHYSICS state of the main sim.
        warmstart : ndarray, shape (nv,)
            The main sim's ``qacc_warmstart``.
        sequences : ndarray, shape (K, nu, H)
            One control column per control step, held for ``interval`` sim steps.

        Returns
        -------
        ndarray, shape (K, H·interval, nstate)
            The state after every sim step (a view of a reused buffer: copy to keep it).
        """
        if self._pool is None:
            raise RuntimeError("SampleRollouts used after close()")
        nsample, nu, horizon = sequences.shape
        init, warm, control, state, sensordata = self._buffers_for(nsample)
        init[:] = initial_state
        warm[:] = warmstart
        control.reshape(nsample, horizon, self.config.interval, nu)[:] = sequences.transpose(
            0, 2, 1
        )[:, :, None, :]
        t0 = time.perf_counter()
        self._pool.rollout(
            [self.model] * nsample,
            self._datas,
            init,
            control,
            skip_checks=True,
            nstep=self.nstep,
            initial_warmstart=warm,
            state=state,
            sensordata=sensordata,
        )
        self.sim_seconds += time.perf_counter() - t0
        self.steps += nsample * self.nstep
        return state

    def returns(
        self, initial_state: np.ndarray, warmstart: np.ndarray, sequences: np.ndarray
    ) -> RolloutReturns:
        """Discounted return of every sequence (−inf where it diverged).

        Large batches (the 512-sample warm-up) run in chunks of at most :attr:`max_batch`
        samples, so the state buffer stays small (samples are independent, so chunking does
        not change any result).
        """
        t0 = float(initial_state[self.layout.time])
        returns, diverged = [], []
        for lo in range(0, len(sequences), self.max_batch):
            states = self.states(initial_state, warmstart, sequences[lo : lo + self.max_batch])
            scored = score_states(states, t0, self.layout, self.config)
            returns.append(scored.returns)
            diverged.append(scored.diverged)
        return RolloutReturns(np.concatenate(returns), np.concatenate(diverged))


def score_states(
    states: np.ndarray, t0: float, layout: StateLayout, config: MPPIConfig
) -> RolloutReturns:
    """Rewards, discounted returns and divergence flags of (K, nstep, nstate) rollouts."""
    diverged = diverged_rows(states, t0, layout, config)
    with np.errstate(invalid="ignore", over="ignore"):
        returns = discounted_returns(step_rewards(states, layout, config), config)
    bad = diverged | ~np.isfinite(returns)
    returns[bad] = -np.inf
    return RolloutReturns(returns=returns, diverged=bad)


def initial_state(model: mujoco.MjModel, qpos: np.ndarray | None = None) -> np.ndarray:
    """FULLPHYSICS state of ``model`` at ``qpos`` (default ``qpos0``), at rest, time 0.

    For an rgdsl robot, ``qpos0`` is the start pose the MJCF stage placed it in.
    """
    import mujoco

    data = mujoco.MjData(model)
    if qpos is not None:
        data.qpos[:] = qpos
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    out = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, out, spec)
    return out
