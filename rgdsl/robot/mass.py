"""The original's body-mass normalisation (docs/compatibility.md §2.2).

Links whose radius is close to 0.045 m (``numpy.isclose`` tolerances) count as body segments.
All their densities are reset to ``length × density`` of the *last* body link found divided by
the summed body length, so with the standard 0.15 m / 3 kg/m segments the body always weighs
0.45 kg whatever the segment count. Limb links keep their density.
"""

from __future__ import annotations

from dataclasses import replace

from rgdsl.derive.attrs import BODY_RADIUS, is_body_radius
from rgdsl.robot.model import Link

__all__ = ["BODY_RADIUS", "is_body_link", "normalize_mass"]


def is_body_link(link: Link) -> bool:
    """``numpy.isclose(link.radius, 0.045)`` (rtol 1e-5, atol 1e-8) without numpy."""
    return is_body_radius(link.radius)


def normalize_mass(links: tuple[Link, ...]) -> tuple[Link, ...]:
    """The links with body densities normalised (unchanged when there is no body link)."""
    body = [link for link in links if is_body_link(link)]
    total = sum(link.length for link in body)
    if not body or total <= 0.0:
        return links
    density = body[-1].length * body[-1].density / total
    return tuple(replace(link, density=density) if is_body_link(link) else link for link in links)
