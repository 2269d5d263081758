"""How fast an evaluated design walked, in m/s: the number a reward of 4.16 stands for.

The reward (``rgdsl.control.reward``) mixes heading, uprightness and forward speed, so a
newcomer cannot read a speed off it. :func:`forward_speed` replays an evaluation's applied
controls from the start pose, each held for ``control_interval`` sim steps (exactly what
``rgc eval --video`` and ``rgc render --controls`` show), and measures how far the root body
moved along world +x, the direction the reward counts as forward.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rgdsl.diag import EvaluationError

if TYPE_CHECKING:
    import mujoco

__all__ = ["forward_speed"]


def forward_speed(model: mujoco.MjModel, controls: np.ndarray, control_interval: int) -> float:
    """Mean velocity of the root along world +x (m/s) over the replayed episode."""
    import mujoco

    controls = np.asarray(controls, dtype=float)
    if controls.ndim != 2 or len(controls) == 0 or controls.shape[1] != model.nu:
        raise EvaluationError(
            f"cannot replay: controls must have shape (T, {model.nu}), got {controls.shape}"
        )
    free = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    if len(free) != 1:
        raise EvaluationError(f"the model has {len(free)} free joints; a robot has one root")
    x = int(model.jnt_qposadr[free[0]])
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    start = float(data.qpos[x])
    for row in controls:
        data.ctrl[:] = row
        for _ in range(control_interval):
            mujoco.mj_step(model, data)
    seconds = len(controls) * control_interval * float(model.opt.timestep)
    return (float(data.qpos[x]) - start) / seconds
