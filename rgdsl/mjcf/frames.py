"""Frames: the original's y-up Bullet world mapped onto MuJoCo's z-up world.

The original simulates in a y-up world (x forward, y up, z lateral) and starts every robot
rotated 180° about y, so the root link's local +x points along world −x and the root segment
is the robot's front (docs/compatibility.md §3, "presimulate"). MuJoCo is z-up. rgdsl rotates
the whole original scene by +90° about x, which maps Bullet (x, y, z) to MuJoCo (x, −z, y):
forward stays +x, up becomes +z, and the original's lateral +z becomes MuJoCo's −y.

Link frames keep their meaning (capsule along local x, the link's "up" is its local y), so
only the root's world orientation changes: ``ROOT_QUAT`` = R_x(90°) · R_y(180°), which is
(w, x, y, z) = (0, 0, √½, √½). Under it the root's local x is world −x, its local y is world
+z and its local z is world +y.

Quaternions are (w, x, y, z) tuples, as MuJoCo writes them.
"""

from __future__ import annotations

import math

from rgdsl.robot.quaternion import quat_conj, quat_mul, quat_rotate
from rgdsl.vectors import Quat, Vec3

__all__ = [
    "BULLET_TO_MUJOCO",
    "ROOT_QUAT",
    "Quat",
    "Vec3",
    "bullet_to_mujoco",
    "quat_conj",
    "quat_mul",
    "quat_rotate",
    "transform_compose",
]

_H = math.sqrt(0.5)

#: Rotation matrix (rows) taking a Bullet world vector to the MuJoCo world: (x, y, z) -> (x, -z, y).
BULLET_TO_MUJOCO: tuple[Vec3, Vec3, Vec3] = ((1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (0.0, 1.0, 0.0))

#: World orientation of the root link at the start: R_x(+90°) (y-up to z-up) after the
#: original's R_y(180°) (root segment in front). Root local +x -> world -x, local +y -> +z.
ROOT_QUAT: Quat = (0.0, 0.0, _H, _H)


def bullet_to_mujoco(v: Vec3) -> Vec3:
    """A point or direction of the original's y-up world in MuJoCo's z-up world."""
    return (v[0], -v[2], v[1])


def transform_compose(pos_a: Vec3, quat_a: Quat, pos_b: Vec3, quat_b: Quat) -> tuple[Vec3, Quat]:
    """Pose of frame b given in frame a, expressed in a's parent: (p_a + R_a p_b, q_a q_b)."""
    r = quat_rotate(quat_a, pos_b)
    return (pos_a[0] + r[0], pos_a[1] + r[1], pos_a[2] + r[2]), quat_mul(quat_a, quat_b)
