"""Simulation constants of the original (original-semantics §0, §3), in MuJoCo's z-up frame."""

from __future__ import annotations

__all__ = [
    "CONDIM",
    "CONE",
    "GRAVITY",
    "NOSLIP_ITERATIONS",
    "ROLLING_FRICTION",
    "SELF_PENETRATION_TOLERANCE",
    "TIMESTEP",
    "TORSIONAL_FRICTION",
]

#: One fixed step of 1/240 s, one substep (the original's default).
TIMESTEP: float = 1.0 / 240.0
#: Gravity along −z (the original's −9.81 along y).
GRAVITY: tuple[float, float, float] = (0.0, 0.0, -9.81)
#: Sliding friction only, as Bullet's default contact (no torsional or rolling resistance).
CONDIM: int = 3
#: Friction cone and post-solve friction sweeps. Bullet's friction is a hard Coulomb limit
#: along the sliding direction, solved by projected Gauss-Seidel (10 sweeps): a circular
#: cone, no creep while sticking. MuJoCo's default pyramid caps |f1| + |f2| (up to 1/√2 of
#: the circle diagonally) and its soft constraints creep; the elliptic cone is the Coulomb
#: circle and the noslip sweeps remove the creep. Passive settling and the frozen lake's
#: rewards depend on it (docs/fidelity.md).
CONE: str = "elliptic"
NOSLIP_ITERATIONS: int = 10
TORSIONAL_FRICTION: float = 0.005
ROLLING_FRICTION: float = 0.0001
#: A self-contact counts as a penetration when its distance is below minus this (metres):
#: capsules that merely touch (distance 0 up to rounding) are not a self-collision.
SELF_PENETRATION_TOLERANCE: float = 1e-6
