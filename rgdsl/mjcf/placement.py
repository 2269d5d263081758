"""Start pose: the robot's front at x = 0 and its lowest point on the ground
(docs/compatibility.md §3, the original's ``presimulate``).

The original reads the world AABB of every link after one step in an empty world and shifts
the robot by (−upper.x, −lower.y, 0) (y up). Bullet's capsule AABB is loose: the rotated box
of half sizes (L/2 + r, r, r). MuJoCo's ``geom_aabb`` for a capsule is the same local box, so
``"bullet"`` placement reproduces the original; ``"tight"`` uses the exact capsule extents.
Placement uses the pose at zero joint angles (``mj_kinematics``: no step, no collision
detection, which on a large overlapping design is what costs time and memory).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rgdsl.diag import MjcfCompileError
from rgdsl.mjcf import names

if TYPE_CHECKING:
    import mujoco

__all__ = ["refusal", "robot_aabb", "start_position"]


def refusal(err: ValueError) -> str:
    """MuJoCo's refusal of a model as one paragraph that says what to change.

    MuJoCo's compiler message spans lines (``Error: ...`` then ``Element name 'hinge1', id
    1``); the emitted names are rgdsl's (``hinge<N>``, ``motor<N>``, ``geom<N>`` belong to link
    N), so the paragraph says how to map them back. The language's checks keep every value
    it knows MuJoCo refuses out of grammars, so what reaches here is an attribute they miss,
    a hand-edited design or grammar object, or a bug.
    """
    lines = [line.strip() for line in str(err).splitlines() if line.strip()]
    detail = "; ".join(lines).removeprefix("Error: ").rstrip(".")
    return (
        f"MuJoCo refuses to build this design's model ({detail}). The names are rgdsl's: "
        f"hinge<N>, motor<N> and geom<N> are link N's joint, motor and shape (`rgc inspect "
        f"DESIGN` lists the links). Change that attribute in the grammar or the design file; "
        f"if every attribute is valid, please report it as an rgdsl bug."
    )


def robot_aabb(
    model: mujoco.MjModel, data: mujoco.MjData, *, tight: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """World (lower, upper) corners of all robot geoms at ``data``'s current pose."""
    import mujoco

    lows, highs = [], []
    for g in range(model.ngeom):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
        if names.link_of_geom_name(name) is None:
            continue
        rot = data.geom_xmat[g].reshape(3, 3)
        pos = data.geom_xpos[g]
        if tight:
            half, radius = model.geom_size[g, 1], model.geom_size[g, 0]
            axis = rot[:, 2]
            if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER:
                extent = half * np.abs(axis) + radius * np.sqrt(np.clip(1.0 - axis * axis, 0, 1))
            else:
                extent = half * np.abs(axis) + radius
            lows.append(pos - extent)
            highs.append(pos + extent)
        else:
            centre = pos + rot @ model.geom_aabb[g, :3]
            extent = np.abs(rot) @ model.geom_aabb[g, 3:]
            lows.append(centre - extent)
            highs.append(centre + extent)
    return np.min(lows, axis=0), np.max(highs, axis=0)


def start_position(
    spec: mujoco.MjSpec, placement: str
) -> tuple[tuple[float, float, float], mujoco.MjModel, mujoco.MjData]:
    """Root body position that puts the robot (in ``spec``, root at the origin) at its start.

    Also returns the robot-only model and its data after ``mj_kinematics`` at the origin.
    """
    import mujoco

    if placement not in ("bullet", "tight"):
        raise MjcfCompileError(f"unknown placement {placement!r}; use 'bullet' or 'tight'")
    try:
        model = spec.compile()
    except ValueError as err:
        raise MjcfCompileError(refusal(err)) from err
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    lower, upper = robot_aabb(model, data, tight=placement == "tight")
    return (float(-upper[0]), 0.0, float(-lower[2])), model, data
