"""Where a camera must stand to see a set of spheres: pinhole geometry, no MuJoCo needed.

MuJoCo's free and tracking cameras look at ``lookat`` from ``distance`` along the direction
given by ``azimuth`` and ``elevation``; its image plane has the model's vertical field of view
``fovy`` and the renderer's aspect ratio. :func:`fit_distance` solves for the smallest distance
at which every sphere (a link's geom centre and bounding radius) lies inside the view frustum,
so the framing of a whole episode (every link at every step) is exact rather than a guess
from the start pose.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fit_distance", "view_basis"]


def view_basis(azimuth: float, elevation: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(forward, up, right)`` unit vectors of MuJoCo's camera at these angles (degrees)."""
    az, el = np.radians(azimuth), np.radians(elevation)
    forward = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    up = np.array([-np.sin(el) * np.cos(az), -np.sin(el) * np.sin(az), np.cos(el)])
    return forward, up, np.cross(forward, up)


def fit_distance(
    centres: np.ndarray,
    radii: np.ndarray,
    lookat: np.ndarray,
    *,
    azimuth: float,
    elevation: float,
    fovy: float,
    aspect: float,
    margin: float = 1.1,
) -> float:
    """The least camera distance from ``lookat`` at which every sphere is inside the frustum.

    Each sphere is bounded by its box in camera coordinates, which is conservative by at most
    the radius; ``margin`` shrinks the usable half-width and half-height by that factor so
    nothing touches the image edge. A sphere behind the lookat point pushes the camera back
    by its depth. Returns 0 for no spheres.
    """
    centres = np.asarray(centres, dtype=float).reshape(-1, 3)
    radii = np.asarray(radii, dtype=float).reshape(-1)
    if len(centres) == 0:
        return 0.0
    forward, up, right = view_basis(azimuth, elevation)
    offset = centres - np.asarray(lookat, dtype=float)
    depth = offset @ forward  # along the view direction, from the lookat point
    tan_y = np.tan(np.radians(fovy) / 2.0)
    tan_x = tan_y * aspect
    need_x = (np.abs(offset @ right) + radii) * margin / tan_x - depth + radii
    need_y = (np.abs(offset @ up) + radii) * margin / tan_y - depth + radii
    return float(max(need_x.max(), need_y.max(), 0.0))
