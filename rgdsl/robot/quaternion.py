"""Quaternion arithmetic on plain tuples, for the kinematic tree's frames.

Quaternions are (w, x, y, z), as MuJoCo writes them. These run per link (robot building, MJCF
emission, GNN features), where plain floats beat numpy's per-call overhead.
"""

from __future__ import annotations

from collections.abc import Sequence

from rgdsl.vectors import Quat, Vec3

__all__ = ["quat_conj", "quat_mul", "quat_rotate"]


def quat_mul(a: Sequence[float], b: Sequence[float]) -> Quat:
    """Hamilton product ``a * b`` (apply ``b`` first, then ``a``).

    Examples
    --------
    >>> quat_mul((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0))
    (0.0, 1.0, 0.0, 0.0)
    """
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def quat_conj(q: Sequence[float]) -> Quat:
    """Conjugate (the inverse of a unit quaternion)."""
    return (q[0], -q[1], -q[2], -q[3])


def quat_rotate(q: Sequence[float], v: Sequence[float]) -> Vec3:
    """Rotate the vector ``v`` by the unit quaternion ``q``."""
    _w, x, y, z = quat_mul(quat_mul(q, (0.0, v[0], v[1], v[2])), quat_conj(q))
    return (x, y, z)
