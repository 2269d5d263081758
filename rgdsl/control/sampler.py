"""RoboGrammar's ``DefaultInputSampler``: history samples and warm-start samples.

Terms. The *plan* U (nu × H) is the current optimum, already shifted. The *history*
(nu × H) holds the last H inputs the main sim applied (zeros at the start). Sample k draws
its noise from its own generator seeded ``seed + k``, so a sample does not depend on how
many others there are or on which thread runs it.

- Even k (history samples): repeat period M = (k/2 mod H/2) + H/2 + 1 (9 … 16 for H = 16).
  The periodic sequence tiles the last M applied inputs; column j of the mean blends from
  the plan to it with t = (j + 1)/H: ``mean_j = t·periodic_j + (1 − t)·U_j``. σ = 0.05.
- Odd k (warm-start samples): mean = U, σ = 0.25.

Noise: a nu × (H + 4) matrix of N(0, σ²) draws, filled column-major as Eigen does, then the
5-tap FIR filter: column j is Σ_i taps[i]·raw[:, j + i]. Its std is ≈ 0.605σ. Targets are
never clipped. The draws come from numpy's PCG64, not libstdc++'s mt19937 + normal
distribution, so samples match the original in distribution, not bit for bit.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from rgdsl.control.config import MPPIConfig

__all__ = ["history_period", "sample_noise", "sample_sequences"]


def history_period(k: int, horizon: int) -> int:
    """Repeat period M of history sample k (k even): (k/2 mod H/2) + H/2 + 1."""
    half = horizon // 2
    return (k // 2) % half + half + 1


def sample_noise(seed: int, nsample: int, nu: int, config: MPPIConfig) -> np.ndarray:
    """Filtered noise of samples 0 … K−1, before scaling by σ.

    Returns
    -------
    ndarray, shape (K, nu, H)
        Sample k's unit-σ filtered noise, drawn from ``default_rng(seed + k)``.
    """
    horizon = config.horizon
    taps = np.asarray(config.fir_taps)
    width = horizon + len(taps) - 1
    raw = np.empty((nsample, nu, width))
    for k in range(nsample):
        draws = np.random.default_rng(seed + k).standard_normal(width * nu)
        raw[k] = draws.reshape(width, nu).T  # column-major fill, as Eigen's setRandom
    out = taps[0] * raw[:, :, :horizon]
    for i in range(1, len(taps)):
        out += taps[i] * raw[:, :, i : i + horizon]
    return out


def sample_sequences(
    plan: np.ndarray, history: np.ndarray, *, seed: int, nsample: int, config: MPPIConfig
) -> np.ndarray:
    """Input sequences of one MPPI update.

    Parameters
    ----------
    plan : ndarray, shape (nu, H)
        Warm start (the previous optimum, shifted).
    history : ndarray, shape (nu, nh), nh >= H
        Inputs the main sim applied, oldest first.
    seed : int
        The update's seed; sample k uses ``seed + k``.
    nsample : int
        K.
    config : MPPIConfig
        Horizon, σs, filter taps.

    Returns
    -------
    ndarray, shape (K, nu, H)
    """
    nu, horizon = plan.shape
    noise = sample_noise(seed, nsample, nu, config)
    ks = np.arange(nsample)
    sigma = np.where(ks % 2 == 0, config.history_sigma, config.warm_sigma)
    out = noise * sigma[:, None, None]
    out += plan[None, :, :]
    even = ks[ks % 2 == 0]
    if len(even) and history.shape[1] >= horizon:
        nh = history.shape[1]
        j = np.arange(horizon)
        period = (even // 2) % (horizon // 2) + horizon // 2 + 1  # (Ke,)
        cols = nh - period[:, None] + j[None, :] % period[:, None]  # (Ke, H)
        periodic = history[:, cols].transpose(1, 0, 2)  # (Ke, nu, H)
        t = (j + 1) / horizon
        out[even] += t * (periodic - plan[None, :, :])
    return out
