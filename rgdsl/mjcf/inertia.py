"""Mass and inertia of links and of rigid groups merged into one MuJoCo body.

The original sets mass = length × density and uses Bullet's box approximation for a capsule:
the inertia of its bounding box (L + 2r) × 2r × 2r (docs/compatibility.md §2.3). Cylinders use
Bullet's cylinder formula about the x axis. Merged groups add the links' inertias about the
group's centre of mass (parallel-axis theorem).
"""

from __future__ import annotations

import numpy as np

from rgdsl.robot.model import Link
from rgdsl.vectors import Quat, Vec3

__all__ = ["composite_inertia", "link_inertia"]


def link_inertia(link: Link) -> Vec3:
    """Principal moments (I_xx, I_yy, I_zz) in the link frame (capsule along x)."""
    m, r, length = link.mass, link.radius, link.length
    if link.shape == "cylinder":
        axial = 0.5 * m * r * r
        lateral = m * (3.0 * r * r + length * length) / 12.0
        return (axial, lateral, lateral)
    axial = 2.0 / 3.0 * m * r * r
    lateral = m * ((length + 2.0 * r) ** 2 + 4.0 * r * r) / 12.0
    return (axial, lateral, lateral)


def _rotation(q: Quat) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def composite_inertia(
    parts: list[tuple[Link, Vec3, Quat]],
) -> tuple[float, Vec3, tuple[float, float, float, float, float, float]]:
    """Mass, centre of mass and full inertia (xx, yy, zz, xy, xz, yz) of links posed in a body.

    ``parts`` holds each link with its centre position and orientation in the body frame.
    Off-diagonal terms below 1e-15 are written as exact zeros, so a single link's inertia is
    diagonal in the output.
    """
    masses = np.array([link.mass for link, _, _ in parts])
    centres = np.array([pos for _, pos, _ in parts], dtype=float)
    total = float(masses.sum())
    com = (masses[:, None] * centres).sum(axis=0) / total
    com[np.abs(com) < 1e-15] = 0.0
    inertia = np.zeros((3, 3))
    for (link, pos, quat), m in zip(parts, masses, strict=True):
        rot = _rotation(quat)
        inertia += rot @ np.diag(link_inertia(link)) @ rot.T
        d = np.asarray(pos, dtype=float) - com
        inertia += m * (float(d @ d) * np.eye(3) - np.outer(d, d))
    inertia[np.abs(inertia) < 1e-15] = 0.0
    full = (
        float(inertia[0, 0]),
        float(inertia[1, 1]),
        float(inertia[2, 2]),
        float(inertia[0, 1]),
        float(inertia[0, 2]),
        float(inertia[1, 2]),
    )
    return total, (float(com[0]), float(com[1]), float(com[2])), full
