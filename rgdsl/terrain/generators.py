"""Terrain generators: the original's seeded task terrains as boxes.

Each generator reproduces one of the original's ``tasks.py`` terrains in MuJoCo's frame
(original (x, y, z) → MuJoCo (x, −z, y); docs/compatibility.md §5). Draws come from
``numpy.random.RandomState(seed)`` in the original's order; where the original builds a
second ``RandomState(seed)`` (gap and step heights) the generator does too, so seed 0 gives
the original's seed-0 coordinates.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from rgdsl.terrain.model import Box

__all__ = ["GENERATORS", "generate_boxes"]


def generate_boxes(top: dict[str, Any], sections: dict[str, Any]) -> list[Box]:
    """All boxes of a validated terrain file: explicit ``[[box]]``es, then each generator's."""
    color = top["color"]
    seed = top["seed"]
    boxes = [
        Box(b["name"], b["center"], b["half_extents"], b["color"] or color)
        for b in sections.get("box", [])
    ]
    # Generated boxes are drawn a shade darker than the plain ones so they stand out.
    shade = (color[0] * 0.8, color[1] * 0.8, color[2] * 0.8, color[3])
    for name, make in GENERATORS.items():
        if name in sections:
            boxes.extend(make(sections[name], seed, shade))
    return boxes


def _ridges(p: dict[str, Any], seed: int, color: tuple) -> list[Box]:
    """RidgedTerrainTask: ridge i at x = N(x_mean, x_std) + i·spacing, top at
    top_first + i·top_step."""
    rng = np.random.RandomState(seed)
    hx, hy, hz = p["half_extents"]
    out = []
    for i in range(p["count"]):
        x = float(rng.normal(p["x_mean"], p["x_std"])) + i * p["spacing"]
        top = p["top_first"] + i * p["top_step"]
        out.append(Box(f"ridge{i}", (x, 0.0, top - hz), (hx, hy, hz), color))
    return out


def _platforms(
    starts: list[float],
    ends: list[float],
    tops: list[float],
    p: dict[str, Any],
    color: tuple,
    stem: str,
) -> list[Box]:
    out = []
    for i, (a, b, top) in enumerate(zip(starts, ends, tops, strict=True)):
        half = 0.5 * (b - a)
        out.append(
            Box(
                f"{stem}{i}",
                (0.5 * (a + b), 0.0, top - p["half_height"]),
                (half, p["half_width"], p["half_height"]),
                color,
            )
        )
    return out


def _gaps(p: dict[str, Any], seed: int, color: tuple) -> list[Box]:
    """GapTerrainTask: jittered gaps of growing width; platform i's top is N(0, i·top_std_step)."""
    n = p["count"]
    centres = (
        p["first_center"]
        + p["spacing"] * np.arange(n)
        + np.random.RandomState(seed).normal(0.0, p["center_std"], n)
    )
    widths = np.linspace(p["width_min"], p["width_max"], n)
    starts = [p["x_min"], *(float(c + w / 2) for c, w in zip(centres, widths, strict=True))]
    ends = [*(float(c - w / 2) for c, w in zip(centres, widths, strict=True)), p["x_max"]]
    heights = np.random.RandomState(seed)
    tops = [float(heights.normal(0.0, p["top_std_step"] * i)) for i in range(n + 1)]
    return _platforms(starts, ends, tops, p, color, "gap_platform")


def _steps(p: dict[str, Any], seed: int, color: tuple) -> list[Box]:
    """SteppedTerrainTask: jittered step edges; the top height is a random walk."""
    n = p["count"]
    edges = (
        p["first_edge"]
        + p["spacing"] * np.arange(n)
        + np.random.RandomState(seed).normal(0.0, p["edge_std"], n)
    )
    starts = [p["x_min"], *(float(e) for e in edges)]
    ends = [*(float(e) for e in edges), p["x_max"]]
    walk = np.random.RandomState(seed)
    tops, top = [], 0.0
    for i in range(n + 1):
        tops.append(top)
        top += float(walk.normal(0.0, min(p["rise_std_step"] * i, p["rise_std_max"])))
    return _platforms(starts, ends, tops, p, color, "step")


def _slalom(p: dict[str, Any], seed: int, color: tuple) -> list[Box]:
    """WallTerrainTask: wall i at x = N(first_x + i·spacing, x_std), y ~ y_means[i % k].

    The original draws the lateral position along its z axis, which is MuJoCo's −y, so the
    y jitter is the negated draw: y = −N(−y_mean, y_std), keeping the original's numbers.
    """
    rng = np.random.RandomState(seed)
    means = p["y_means"]
    out = []
    for i in range(p["count"]):
        x = float(rng.normal(p["first_x"] + i * p["spacing"], p["x_std"]))
        y = -float(rng.normal(-means[i % len(means)], p["y_std"]))
        out.append(Box(f"wall{i}", (x, y, p["center_z"]), p["half_extents"], color))
    return out


#: The generator sections of a terrain file and what each makes, in the order their boxes are
#: added. The one list of generators: the file format's validation reads its names from here.
GENERATORS: dict[str, Callable[[dict[str, Any], int, tuple], list[Box]]] = {
    "ridges": _ridges,
    "gaps": _gaps,
    "steps": _steps,
    "slalom": _slalom,
}
