"""Hostile terrain files: every value validated up front, each error located and with a fix."""

from __future__ import annotations

import pytest

from rgdsl.control.config import SIZE_LIMITS
from rgdsl.diag import TerrainError
from rgdsl.terrain import parse_terrain
from rgdsl.terrain.format import MAX_BOXES, MAX_HORIZON, MAX_TERRAIN_BYTES

BASE = 'description = "x"\nfriction = 0.5\n'
FLOOR = '[[box]]\nname = "floor"\ncenter = [0.0, 0.0, -1.0]\nhalf_extents = [20.0, 10.0, 1.0]\n'
RIDGES = (
    "[ridges]\ncount = {count}\nx_mean = 1.0\nspacing = 1.0\nx_std = 0.1\n"
    "half_extents = [0.1, 10.0, 0.2]\ntop_first = 0.0\ntop_step = 0.01\n"
)
OVERLAPPING_GAPS = (
    "[gaps]\nx_min = -1.0\nx_max = 1.0\ncount = 20\nfirst_center = 0.0\nspacing = 0.0\n"
    "center_std = 0.0\nwidth_min = 0.5\nwidth_max = 0.5\ntop_std_step = 0.0\n"
    "half_height = 0.5\nhalf_width = 1.0\n"
)
STEPS = (
    "[steps]\nx_min = -20.0\nx_max = 20.0\ncount = 4\nfirst_edge = 0.0\nspacing = 0.5\n"
    "edge_std = 0.1\nrise_std_step = -1\nrise_std_max = 0.1\nhalf_height = 1.0\n"
    "half_width = 10.0\n"
)

#: name -> (file text, line of the error, words the message must contain)
CASES: dict[str, tuple[str, int, str]] = {
    "NaN friction": ('description = "x"\nfriction = nan\n' + FLOOR, 2, "friction must be a finite"),
    "infinite friction": ('description = "x"\nfriction = inf\n' + FLOOR, 2, "finite"),
    "NaN box centre": (
        BASE + FLOOR.replace("[0.0, 0.0, -1.0]", "[nan, 0.0, -1.0]"),
        5,
        "box[0].center must be a finite number",
    ),
    "infinite extent": (
        BASE + FLOOR.replace("[20.0, 10.0, 1.0]", "[inf, 10.0, 1.0]"),
        6,
        "box[0].half_extents must be a finite",
    ),
    "huge extent": (
        BASE + FLOOR.replace("[20.0, 10.0, 1.0]", "[1e9, 10.0, 1.0]"),
        6,
        "must lie within",
    ),
    "zero-size box": (
        BASE + FLOOR.replace("[20.0, 10.0, 1.0]", "[20.0, 0.0, 1.0]"),
        6,
        "box[0].half_extents must all be at least",
    ),
    "no boxes": (BASE, 1, "no boxes"),
    "nothing under the start": (
        BASE + FLOOR.replace("[0.0, 0.0, -1.0]", "[100.0, 0.0, -1.0]"),
        1,
        "under the robot's start",
    ),
    "zero-length generated platforms": (
        BASE + FLOOR + OVERLAPPING_GAPS,
        7,
        "[gaps] generates box 'gap_platform1'",
    ),
    "generator count past the cap": (
        BASE + FLOOR + RIDGES.format(count=100_000_000),
        8,
        f"ridges.count is 100000000, more than the limit of {MAX_BOXES}",
    ),
    "boxes past the cap in total": (
        BASE + FLOOR + RIDGES.format(count=MAX_BOXES),
        1,
        f"{MAX_BOXES + 1} boxes",
    ),
    "horizon past the cap": (
        BASE + FLOOR + "[control]\nhorizon = 1000000000\n",
        8,
        f"control.horizon must be an even number from 2 to {MAX_HORIZON}",
    ),
    "odd horizon": (BASE + FLOOR + "[control]\nhorizon = 33\n", 8, "even"),
    "deeply nested arrays": (BASE + "x = " + "[" * 5000 + "]" * 5000 + "\n", 1, "nested"),
    "negative spacing": (
        BASE + FLOOR + RIDGES.format(count=2).replace("spacing = 1.0", "spacing = -1.0"),
        10,
        "ridges.spacing must be non-negative",
    ),
    "negative rise std (an integer)": (BASE + FLOOR + STEPS, 14, "steps.rise_std_step must be"),
    "negative platform height std": (
        BASE + FLOOR + OVERLAPPING_GAPS.replace("top_std_step = 0.0", "top_std_step = -0.1"),
        16,
        "gaps.top_std_step must be non-negative",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_terrain_is_refused_at_its_line_with_a_fix(case: str) -> None:
    text, line, says = CASES[case]
    with pytest.raises(TerrainError) as err:
        parse_terrain(text, path="hostile.toml")
    diag = err.value.diagnostics[0]
    assert diag.span.path == "hostile.toml" and diag.span.line == line
    assert says in diag.message and diag.help


def test_a_file_over_the_size_limit_is_refused_unparsed() -> None:
    with pytest.raises(TerrainError, match="more than the limit"):
        parse_terrain(BASE + FLOOR + "#" * MAX_TERRAIN_BYTES, path="big.toml")


def test_the_terrain_horizon_bound_is_the_controllers() -> None:
    assert MAX_HORIZON == SIZE_LIMITS["horizon"]


def test_a_terrain_at_the_box_cap_is_accepted() -> None:
    terrain = parse_terrain(BASE + FLOOR + RIDGES.format(count=MAX_BOXES - 1), path="t.toml")
    assert len(terrain.boxes) == MAX_BOXES
