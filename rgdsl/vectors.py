"""The plain-tuple vector types every stage shares (one definition, below all of them).

Tuples rather than numpy arrays: they are hashable, so the frozen records that hold them
(attributes, links, boxes) stay comparable and usable as keys, and per-link arithmetic on a
few floats is faster in plain Python than through numpy's per-call overhead.
"""

from __future__ import annotations

__all__ = ["Quat", "Rgba", "Vec3"]

#: A point or direction (x, y, z); an RGB colour where a field says so.
Vec3 = tuple[float, float, float]
#: A unit quaternion (w, x, y, z), as MuJoCo writes them.
Quat = tuple[float, float, float, float]
#: A colour with opacity (r, g, b, a), each in [0, 1].
Rgba = tuple[float, float, float, float]
