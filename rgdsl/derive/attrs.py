"""Attribute records of terminal links and joints, in SI units.

These are the values a design graph carries on its terminal nodes (:class:`LinkAttrs`) and
terminal edges (:class:`JointAttrs`). The defaults are the original RoboGrammar's struct
defaults (``docs/compatibility.md`` §1.2), so a grammar imported from the original's DOT format
and the same grammar written in ``.rg`` compile to equal records.

All lengths are metres, angles radians, densities kg per metre of link length (RoboGrammar's
density is per unit *length*: mass = length × density), torques N·m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any, Literal

from rgdsl.vectors import Vec3

__all__ = [
    "BODY_RADIUS",
    "JOINT_FIELDS",
    "LINK_FIELDS",
    "JointAttrs",
    "LinkAttrs",
    "axis_angle_quaternion",
    "is_body_radius",
]

#: Radius that marks a body segment in the original RoboGrammar: every link of this radius gets
#: its density rewritten by the body-mass normalisation (docs/compatibility.md §2.2,
#: :mod:`rgdsl.robot.mass`). Here, below the robot layer, so that ``rgc check`` can warn.
BODY_RADIUS = 0.045


def is_body_radius(radius: float) -> bool:
    """``numpy.isclose(radius, 0.045)`` (rtol 1e-5, atol 1e-8), as the original tests it."""
    return abs(radius - BODY_RADIUS) <= 1e-8 + 1e-5 * BODY_RADIUS


Shape = Literal["capsule", "cylinder"]
JointType = Literal["fixed", "hinge", "free"]
ControlMode = Literal["position", "velocity"]


def axis_angle_quaternion(axis: Vec3, angle: float) -> tuple[float, float, float, float]:
    """Quaternion (w, x, y, z) of a rotation by ``angle`` radians about ``axis``.

    The axis is normalised here (the original passes it to Eigen unnormalised; every shipped
    grammar uses unit axes, so the two agree on them).

    Examples
    --------
    >>> w, x, y, z = axis_angle_quaternion((0.0, 1.0, 0.0), math.pi / 2)
    >>> round(w, 6), round(y, 6)
    (0.707107, 0.707107)
    """
    n = math.sqrt(sum(a * a for a in axis))
    if n == 0.0 or angle == 0.0:
        return (1.0, 0.0, 0.0, 0.0)
    s = math.sin(angle / 2.0) / n
    return (math.cos(angle / 2.0), axis[0] * s, axis[1] * s, axis[2] * s)


@dataclass(frozen=True)
class LinkAttrs:
    """A rigid link: a capsule or cylinder lying along its local x axis."""

    shape: Shape = "capsule"
    length: float = 1.0
    radius: float = 0.05
    density: float = 1.0
    friction: float = 0.9
    color: Vec3 = (0.45, 0.5, 0.55)
    base: bool = False

    @property
    def mass(self) -> float:
        """Mass before the original's body-mass normalisation (length × density)."""
        return self.length * self.density

    def with_values(self, **values: Any) -> LinkAttrs:
        return replace(self, **values)


@dataclass(frozen=True)
class JointAttrs:
    """The joint an edge makes between its parent (source) and child (target) links.

    ``offset`` is the position along the parent (0 = start, 1 = end). ``rotation_axis`` and
    ``rotation_angle`` give the joint-frame rotation from parent to child; the child's frame is
    the parent's rotated by the *conjugate* of it (docs/compatibility.md §2.3). ``axis`` is the
    hinge axis in the child joint frame. ``limits`` is ``None`` for an unlimited hinge.
    """

    type: JointType = "hinge"
    offset: float = 1.0
    rotation_axis: Vec3 = (0.0, 0.0, 1.0)
    rotation_angle: float = 0.0
    axis: Vec3 = (0.0, 0.0, 1.0)
    kp: float = 0.01
    kd: float = 0.5
    torque: float = 1.0
    control: ControlMode = "position"
    limits: tuple[float, float] | None = None
    color: Vec3 = (1.0, 0.5, 0.3)

    @property
    def quaternion(self) -> tuple[float, float, float, float]:
        """Joint rotation as (w, x, y, z)."""
        return axis_angle_quaternion(self.rotation_axis, self.rotation_angle)

    def with_values(self, **values: Any) -> JointAttrs:
        return replace(self, **values)


LINK_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(LinkAttrs))
JOINT_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(JointAttrs))
