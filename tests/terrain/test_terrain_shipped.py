"""Shipped terrains: the original's dimensions and its seed-0 coordinates (original-semantics §5).

Coordinates are MuJoCo's: the original's (x, y, z) is (x, −z, y) here, so heights are z and
the original's lateral z is −y.
"""

from __future__ import annotations

import itertools

import pytest

from rgdsl.terrain import list_terrains, load_terrain

RIDGE_X = [
    0.676,
    1.540,
    2.598,
    3.724,
    4.687,
    5.402,
    6.595,
    7.485,
    8.490,
    9.541,
    10.514,
    11.645,
    12.576,
    13.512,
    14.544,
    15.533,
    16.649,
    17.480,
    18.531,
    19.415,
]
GAP_CENTRE_X = [-9.687, 1.103, 2.064, 3.156, 4.200, 5.039, 5.993, 7.035, 7.982, 9.010]
GAP_HALF_WIDTH = [10.313, 0.377, 0.463, 0.487, 0.395, 0.260]
GAP_TOP = [0.000, 0.004, 0.020, 0.067, 0.075, -0.049, 0.057]
STEP_TOPS = [0, 0, 0.006, 0.035, 0.136, 0.248, 0.175, 0.261, 0.245, 0.235, 0.276, 0.291]
WALL_XZ = [
    (0.676, -0.460),
    (2.598, 0.724),
    (4.687, -0.598),
    (6.595, 0.485),
    (8.490, -0.459),
    (10.514, 0.645),
    (12.576, -0.488),
    (14.544, 0.533),
    (16.649, -0.521),
    (18.531, 0.415),
]
TOL = 1.5e-3  # the table is rounded to 3 decimals


def top(box) -> float:
    return box.center[2] + box.half_extents[2]


def boxes(terrain, prefix: str) -> list:
    return [b for b in terrain.boxes if b.name.startswith(prefix)]


def test_every_shipped_terrain_is_listed_with_a_description() -> None:
    names = [name for name, _ in list_terrains()]
    assert names == ["flat", "frozen_lake", "gap", "ridged", "stepped", "wall"]
    assert all(description for _, description in list_terrains())


@pytest.mark.parametrize(
    ("name", "friction", "half"), [("flat", 0.5, (40, 10, 1)), ("frozen_lake", 0.05, (20, 10, 1))]
)
def test_flat_floors_have_their_top_at_zero(name: str, friction: float, half: tuple) -> None:
    terrain = load_terrain(name)
    (floor,) = terrain.boxes
    assert floor.half_extents == half and top(floor) == 0.0
    assert terrain.friction == friction


def test_frozen_lake_is_ice_coloured() -> None:
    assert load_terrain("frozen_lake").boxes[0].rgba == (0.8, 0.9, 1.0, 1.0)


def test_ridges_match_the_originals_seed0_positions_and_heights() -> None:
    ridges = boxes(load_terrain("ridged"), "ridge")
    assert [b.center[0] for b in ridges] == pytest.approx(RIDGE_X, abs=TOL)
    assert [top(b) for b in ridges] == pytest.approx([0.02 * (i + 1) for i in range(20)])
    assert all(b.half_extents == (0.1, 10.0, 0.2) for b in ridges)


def test_gap_platforms_match_the_originals_seed0_layout() -> None:
    terrain = load_terrain("gap")
    platforms = boxes(terrain, "gap_platform")
    assert len(platforms) == 21
    assert [b.center[0] for b in platforms[:10]] == pytest.approx(GAP_CENTRE_X, abs=TOL)
    assert [b.half_extents[0] for b in platforms[:6]] == pytest.approx(GAP_HALF_WIDTH, abs=TOL)
    assert [top(b) for b in platforms[:7]] == pytest.approx(GAP_TOP, abs=TOL)
    assert platforms[-1].center[0] == pytest.approx(19.83, abs=0.01)
    assert top(platforms[-1]) == pytest.approx(-0.511, abs=TOL)
    assert platforms[0].center[0] - platforms[0].half_extents[0] == -20.0
    assert platforms[-1].center[0] + platforms[-1].half_extents[0] == pytest.approx(20.0)
    (catch,) = boxes(terrain, "catch_floor")
    assert top(catch) == -1.0


def test_gaps_widen_from_10_to_50_cm() -> None:
    platforms = boxes(load_terrain("gap"), "gap_platform")
    gaps = [
        (b.center[0] - b.half_extents[0]) - (a.center[0] + a.half_extents[0])
        for a, b in itertools.pairwise(platforms)
    ]
    assert gaps[0] == pytest.approx(0.1) and gaps[-1] == pytest.approx(0.5)


def test_steps_match_the_originals_seed0_random_walk() -> None:
    steps = boxes(load_terrain("stepped"), "step")
    assert len(steps) == 41
    assert [top(b) for b in steps[:12]] == pytest.approx(STEP_TOPS, abs=TOL)
    assert [top(b) for b in steps[-3:]] == pytest.approx([0.857, 0.818, 0.788], abs=TOL)
    assert steps[0].center[0] - steps[0].half_extents[0] == -20.0


def test_wall_slalom_matches_the_originals_seed0_coordinates() -> None:
    terrain = load_terrain("wall")
    walls = boxes(terrain, "wall")
    assert len(walls) == 10
    # The original's (x, z) lateral coordinate is MuJoCo's (x, -y).
    assert [(b.center[0], -b.center[1]) for b in walls] == [
        pytest.approx(xz, abs=TOL) for xz in WALL_XZ
    ]
    assert all(b.half_extents == (0.05, 0.25, 0.5) and b.center[2] == 0.0 for b in walls)
    sides = boxes(terrain, "side_")
    assert sorted(b.center[1] for b in sides) == [-1.0, 1.0]


def test_only_the_wall_sets_the_mppi_horizon_hint() -> None:
    assert load_terrain("wall").horizon == 32
    assert all(
        load_terrain(n).horizon is None for n in ("flat", "ridged", "gap", "stepped", "frozen_lake")
    )


def test_every_terrain_starts_the_robot_on_ground_at_height_zero() -> None:
    for name, _ in list_terrains():
        assert load_terrain(name).top_at_start == pytest.approx(0.0), name
