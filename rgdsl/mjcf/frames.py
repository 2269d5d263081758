"""Frames: the original's y-up Bullet world mapped onto MuJoCo's z-up world.

The original simulates in a y-up world (x forward, y up, z lateral) and starts every robot
rotated 180° about y, so the root link's local +x points along world −x and the root segment
is the robot's front (original-semantics §3, "presimulate"). MuJoCo is z-up. rgdsl rotates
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


# --- the original's reward in MuJoCo's frame ------------------------------------------------
# The original (§4.4) scores, per sim step, with the base link's world axes in Bullet's y-up
# world:  r = −2·(base x-axis)ₓ + 2·(base y-axis)ᵧ + 2·vₓ.  Under R_x(90°) the world x
# component is unchanged and Bullet's world y is MuJoCo's world z, while the base's *local*
# axes keep their meaning. So in MuJoCo, with R = the root body's xmat (columns = local axes
# in world coordinates) and v = the world velocity of the root link's centre (the root body
# origin, i.e. the free joint's qvel[0:3]):
#
#     r = −2·R[0, 0] + 2·R[2, 1] + 2·v[0]
#
# Upright and heading +x (local x along −x, local y along +z) gives R[0, 0] = −1, R[2, 1] = 1,
# so a still robot scores 4 per sim step, as in the original.

#: (world component, local axis column, weight) of the heading and uprightness terms.
HEADING_TERM: tuple[int, int, float] = (0, 0, -2.0)
UPRIGHT_TERM: tuple[int, int, float] = (2, 1, 2.0)
#: weight of the world-x velocity of the root link's centre.
VELOCITY_WEIGHT: float = 2.0
