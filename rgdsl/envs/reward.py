"""The original's forward-locomotion reward in MuJoCo's z-up frame, for the dm_control
environments.

``r = dir·R[:, 0] + up·R[:, 1] + vel·v`` per sim step, where ``R`` is the root body's rotation
matrix (``data.xmat`` of body ``link0``, row-major) and ``v`` the world linear velocity of the
root link's centre (the free joint's ``qvel[0:3]``). The weights are MPPI's defaults,
:data:`rgdsl.control.config.REWARD_DIR` and its siblings (``−2·R[0, 0] + 2·R[2, 1] + 2·v[0]``),
so an environment scores a state exactly as an evaluation does; an upright robot standing
still scores 4.0.
"""

from __future__ import annotations

import numpy as np

from rgdsl.control.config import REWARD_DIR, REWARD_UP, REWARD_VEL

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
    r = rot[..., :, 0] @ REWARD_DIR + rot[..., :, 1] @ REWARD_UP + vel @ REWARD_VEL
    return float(r) if np.ndim(r) == 0 else r
