"""Simulation constants of the original (docs/compatibility.md §0, §3), in MuJoCo's z-up frame."""

from __future__ import annotations

__all__ = [
    "CONDIM",
    "GRAVITY",
    "ROLLING_FRICTION",
    "SELF_PENETRATION_TOLERANCE",
    "TIMESTEP",
    "TORSIONAL_FRICTION",
    "contact_friction",
]

#: One fixed step of 1/240 s, one substep (the original's default).
TIMESTEP: float = 1.0 / 240.0
#: Gravity along −z (the original's −9.81 along y).
GRAVITY: tuple[float, float, float] = (0.0, 0.0, -9.81)
#: Sliding friction only, as Bullet's default contact (no torsional or rolling resistance).
CONDIM: int = 3
#: The friction cone and contact softness are chosen per evaluation: rgdsl.mjcf.contact.
TORSIONAL_FRICTION: float = 0.005
ROLLING_FRICTION: float = 0.0001

#: A self-contact counts as a penetration when its distance is below minus this (metres):
#: capsules that merely touch (distance 0 up to rounding) are not a self-collision.
SELF_PENETRATION_TOLERANCE: float = 1e-6


def contact_friction(terrain_friction: float, link_friction: float) -> float:
    """The sliding friction of a robot–terrain contact: the original's *product* of the two
    factors (Bullet multiplies), where MuJoCo would take the larger one. The one place the
    rule is written; the terrain geoms and the per-link contact pairs both use it.

    >>> round(contact_friction(0.5, 0.9), 12)
    0.45
    """
    return terrain_friction * link_friction
