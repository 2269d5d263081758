"""RoboGrammar's forward-speed reward, computed from MuJoCo state arrays in one numpy pass.

Frame convention (shared with ``rgdsl.mjcf``): the robot's root is the body of the model's
single free joint. Its local x runs along the root capsule and its local y is the link's
"up"; the robot starts rotated so local +x points along world −x and walks toward +x in a
z-up world. With R the root's world-from-body rotation (from the free joint's quaternion)
and v its linear velocity (the free joint's first three dofs, world frame), one sim step
scores ``dir·R[:,0] + up·R[:,1] + vel·v``; with the default weights that is
``−2·R[0,0] + 2·R[2,1] + 2·v_x``, so an upright robot standing still scores 4.

States are rows of ``mjSTATE_FULLPHYSICS`` (time, qpos, qvel, act, …), the layout
``mujoco.rollout`` returns; :class:`StateLayout` records where the free joint lives in it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from rgdsl.diag import EvaluationError

if TYPE_CHECKING:
    import mujoco

    from rgdsl.control.config import MPPIConfig

__all__ = ["StateLayout", "step_rewards"]


@dataclass(frozen=True)
class StateLayout:
    """Column offsets of the root's free joint inside a FULLPHYSICS state row.

    Attributes
    ----------
    nstate : int
        Length of a state row.
    pos : int
        Column of the free joint's x position (quaternion w, x, y, z at pos+3 … pos+6).
    vel : int
        Column of the free joint's linear velocity x (world frame).
    time : int
        Column of the sim time (0 in MuJoCo's layout).
    """

    nstate: int
    pos: int
    vel: int
    time: int = 0

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> StateLayout:
        """Locate the root free joint; a model without exactly one is an EvaluationError."""
        import mujoco

        free = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
        if len(free) != 1:
            raise EvaluationError(
                f"the model has {len(free)} free joints; the reward needs exactly one, "
                f"on the robot's root body."
            )
        nstate = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        qpos_start = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_TIME)
        qvel_start = qpos_start + model.nq
        return cls(
            nstate=nstate,
            pos=qpos_start + int(model.jnt_qposadr[free[0]]),
            vel=qvel_start + int(model.jnt_dofadr[free[0]]),
        )


def step_rewards(states: np.ndarray, layout: StateLayout, config: MPPIConfig) -> np.ndarray:
    """Per-step reward of every state row.

    Parameters
    ----------
    states : ndarray, shape (..., nstate)
        FULLPHYSICS state rows (e.g. the (K, nstep, nstate) array of a rollout).
    layout : StateLayout
        Where the root free joint is in a row.
    config : MPPIConfig
        Supplies the weights ``reward_dir``, ``reward_up``, ``reward_vel``.

    Returns
    -------
    ndarray, shape (...)
        The reward of each state; non-finite where the state is.
    """
    p = layout.pos
    w = states[..., p + 3]
    x = states[..., p + 4]
    y = states[..., p + 5]
    z = states[..., p + 6]
    # Normalise: MuJoCo keeps the quaternion unit-length up to rounding, but a drifting norm
    # must not inflate the orientation terms.
    inv = 1.0 / (w * w + x * x + y * y + z * z)
    dx, dy, dz = config.reward_dir
    ux, uy, uz = config.reward_up
    vx, vy, vz = config.reward_vel
    out = np.zeros(states.shape[:-1])
    if dx or dy or dz:
        # column 0 of R: local x axis in world
        out += dx * (1.0 - 2.0 * (y * y + z * z) * inv)
        out += dy * (2.0 * (x * y + w * z) * inv)
        out += dz * (2.0 * (x * z - w * y) * inv)
    if ux or uy or uz:
        # column 1 of R: local y axis in world
        out += ux * (2.0 * (x * y - w * z) * inv)
        out += uy * (1.0 - 2.0 * (x * x + z * z) * inv)
        out += uz * (2.0 * (y * z + w * x) * inv)
    v = layout.vel
    if vx:
        out += vx * states[..., v]
    if vy:
        out += vy * states[..., v + 1]
    if vz:
        out += vz * states[..., v + 2]
    return out
