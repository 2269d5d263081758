"""Replay a control sequence once and keep what pictures of it need.

Videos and time-lapses show the same episode, and their cameras must be placed before the
first picture: the whole path has to be known to frame it. :func:`replay` therefore simulates
once, keeps the physics state at the steps that become pictures, and measures where the
robot's links went at every step (not only at the pictured ones, so a leg swung high between
two frames still fits). Controls are applied as ``rgc eval`` recorded them: row ``k`` is held
for ``control_interval`` sim steps, the last row after the sequence ends.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from rgdsl.diag import ConfigError

if TYPE_CHECKING:
    import mujoco

__all__ = ["Episode", "replay", "robot_geoms"]


@dataclass(frozen=True)
class Episode:
    """States of one replayed episode at its pictured steps, and the space its robot used.

    ``states[k]`` is the FULLPHYSICS state before step ``steps[k]``; ``low``/``high`` bound
    every robot geom (centre ± bounding radius) over all steps; ``reach`` is the largest
    distance from the root's subtree centre of mass to the edge of a robot geom at any step,
    which is what a camera tracking that centre must fit.
    """

    steps: tuple[int, ...]
    times: tuple[float, ...]
    states: np.ndarray
    low: np.ndarray
    high: np.ndarray
    reach: float


def robot_geoms(model: mujoco.MjModel) -> np.ndarray:
    """Indices of the robot's geoms (those on a body other than the world: not the terrain)."""
    return np.flatnonzero(model.geom_bodyid > 0)


def check_controls(model: mujoco.MjModel, controls: np.ndarray | None) -> np.ndarray | None:
    """``controls`` as a (T, nu) float array for ``model``; ConfigError naming the shape."""
    if controls is None:
        return None
    controls = np.asarray(controls, dtype=float)
    if controls.ndim != 2 or controls.shape[1] != model.nu or len(controls) == 0:
        raise ConfigError(f"controls must have shape (T, {model.nu}), got {controls.shape}")
    return controls


def replay(
    model: mujoco.MjModel,
    steps: Sequence[int],
    *,
    controls: np.ndarray | None = None,
    control_interval: int = 16,
) -> Episode:
    """Simulate from the start pose up to ``max(steps)``, keeping the state at each of ``steps``.

    ``controls`` is (T, nu) joint targets; ``None`` holds every target at zero.
    """
    import mujoco

    controls = check_controls(model, controls)
    wanted = sorted({int(s) for s in steps})
    if not wanted or wanted[0] < 0:
        raise ConfigError(f"replay needs non-negative steps to keep, got {list(steps)[:5]}")
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geoms = robot_geoms(model)
    radii = model.geom_rbound[geoms]
    root = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "link0")
    low = np.full(3, np.inf)
    high = np.full(3, -np.inf)
    reach = 0.0
    states = np.empty((len(wanted), mujoco.mj_stateSize(model, spec)))
    keep = 0
    for step in range(wanted[-1] + 1):
        if step == wanted[keep]:
            mujoco.mj_getState(model, data, states[keep], spec)
            keep += 1
        mujoco.mj_step1(model, data)  # positions of this step's pose: exact, and no extra cost
        if len(geoms):
            centres = data.geom_xpos[geoms]
            low = np.minimum(low, (centres - radii[:, None]).min(axis=0))
            high = np.maximum(high, (centres + radii[:, None]).max(axis=0))
            centre = data.subtree_com[max(root, 0)]
            reach = max(reach, float((np.linalg.norm(centres - centre, axis=1) + radii).max()))
        if keep == len(wanted):
            break
        if controls is not None:
            data.ctrl[:] = controls[min(step // control_interval, len(controls) - 1)]
        mujoco.mj_step2(model, data)
    if not len(geoms):
        low = high = np.zeros(3)
    timestep = float(model.opt.timestep)
    return Episode(
        steps=tuple(wanted),
        times=tuple(s * timestep for s in wanted),
        states=states,
        low=low,
        high=high,
        reach=reach,
    )
