"""The original's forward-locomotion reward (§4.4) in MuJoCo's z-up frame.

``r = −2·R[0, 0] + 2·R[2, 1] + 2·v[0]`` per sim step, where ``R`` is the root body's rotation
matrix (``data.xmat`` of body ``link0``, row-major) and ``v`` the world linear velocity of the
root link's centre (the free joint's ``qvel[0:3]``). See :mod:`rgdsl.mjcf.frames` for the
derivation. An upright robot standing still scores 4.0.
"""

from __future__ import annotations

import numpy as np

from rgdsl.mjcf.frames import HEADING_TERM, UPRIGHT_TERM, VELOCITY_WEIGHT

__all__ = ["forward_reward"]


def forward_reward(xmat: np.ndarray, linvel: np.ndarray) -> np.ndarray | float:
    """Reward of one or many states.

    Parameters
    ----------
    xmat:
        Root body rotation, shape (9,) or (3, 3), or batched (..., 9) / (..., 3, 3).
    linvel:
        World linear velocity of the root body origin, shape (..., 3).
    """
    xmat = np.asarray(xmat, dtype=float)
    rot = xmat.reshape(*xmat.shape[:-1], 3, 3) if xmat.shape[-1] == 9 else xmat
    vel = np.asarray(linvel, dtype=float)
    (hr, hc, hw), (ur, uc, uw) = HEADING_TERM, UPRIGHT_TERM
    r = hw * rot[..., hr, hc] + uw * rot[..., ur, uc] + VELOCITY_WEIGHT * vel[..., 0]
    return float(r) if np.ndim(r) == 0 else r
