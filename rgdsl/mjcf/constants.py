"""Simulation constants of the original (docs/compatibility.md §0, §3), in MuJoCo's z-up frame."""

from __future__ import annotations

from collections.abc import Mapping

__all__ = [
    "CONDIM",
    "CONE",
    "CONTACT_SOLIMP",
    "CONTACT_SOLREF",
    "GRAVITY",
    "IMPRATIO",
    "NOSLIP_ITERATIONS",
    "ROLLING_FRICTION",
    "SELF_PENETRATION_TOLERANCE",
    "TIMESTEP",
    "TORSIONAL_FRICTION",
    "contact_friction",
    "contact_identity",
    "same_contact",
]

#: One fixed step of 1/240 s, one substep (the original's default).
TIMESTEP: float = 1.0 / 240.0
#: Gravity along −z (the original's −9.81 along y).
GRAVITY: tuple[float, float, float] = (0.0, 0.0, -9.81)
#: Sliding friction only, as Bullet's default contact (no torsional or rolling resistance).
CONDIM: int = 3
#: Friction cone and post-solve friction sweeps. Bullet's friction is a hard Coulomb circle;
#: MuJoCo's default pyramid caps |f1| + |f2| and its soft constraints let sticking contacts
#: creep. The elliptic cone with 10 noslip sweeps is closer to Bullet, but with the default
#: motor law it moved rewards by less than the seed noise and left the passive errors at
#: 9-15 mm, while making each simulated step 1.5-10x dearer (docs/fidelity.md, "Friction").
#: The pyramid is kept on cost; both values are part of a search's evaluator identity.
CONE: str = "pyramidal"
NOSLIP_ITERATIONS: int = 0
#: Contact softness of every robot and terrain geom and explicit pair: MuJoCo's solref
#: (time constant in s, damping ratio) and solimp (d0, dwidth, width, midpoint, power).
#: Bullet's contacts are hard (approach velocity removed in one step, ERP 0.2, no mixing),
#: which MuJoCo reproduces with solref (-0.2/dt^2, -1/dt) and solimp 0.99. That settles the
#: Flat reference design where the original does (3.1 mm against 14.3 mm) but moved no paper
#: reward beyond its seed range and made Ridged worse, so MuJoCo's soft defaults stay
#: (docs/fidelity.md, "Contact stiffness and hardness"). Recorded in the evaluator identity.
CONTACT_SOLREF: tuple[float, float] = (0.02, 1.0)
CONTACT_SOLIMP: tuple[float, float, float, float, float] = (0.9, 0.95, 0.001, 0.5, 2.0)
#: Ratio of frictional to normal contact impedance (MuJoCo's default 1).
IMPRATIO: float = 1.0
#: MuJoCo's own values of the three settings above.
_MUJOCO_SOFTNESS = {"impratio": 1.0, "solref": [0.02, 1.0], "solimp": [0.9, 0.95, 0.001, 0.5, 2.0]}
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


def contact_identity() -> dict[str, object]:
    """The contact model as a search store records it, so that results simulated with
    another one are never reused. A softness setting at MuJoCo's own value is left out:
    every store made before those settings existed keeps its identity.

    >>> contact_identity()
    {'cone': 'pyramidal', 'noslip_iterations': 0}
    """
    softness = {
        "impratio": float(IMPRATIO),
        "solref": [float(x) for x in CONTACT_SOLREF],
        "solimp": [float(x) for x in CONTACT_SOLIMP],
    }
    out: dict[str, object] = {"cone": CONE, "noslip_iterations": NOSLIP_ITERATIONS}
    out.update({k: v for k, v in softness.items() if v != _MUJOCO_SOFTNESS[k]})
    return out


def same_contact(recorded: Mapping[str, object], current: Mapping[str, object]) -> bool:
    """True when two :func:`contact_identity` records name one contact model.

    A softness setting recorded at MuJoCo's own value is the same model as one left out:
    stores made while :func:`contact_identity` still recorded every setting (it now leaves
    the default ones out) describe the same physics, and a resume must not refuse them.

    >>> same_contact({"cone": "pyramidal", "noslip_iterations": 0, "impratio": 1.0},
    ...              contact_identity())
    True
    >>> same_contact({"cone": "elliptic", "noslip_iterations": 0}, contact_identity())
    False
    """

    def meaning(record: Mapping[str, object]) -> dict[str, object]:
        return {k: v for k, v in record.items() if _MUJOCO_SOFTNESS.get(k, _NONE) != v}

    return meaning(recorded) == meaning(current)


_NONE = object()
