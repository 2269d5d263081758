"""The terrain file format: user files, seeds and located, actionable errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from rgdsl.diag import TerrainError
from rgdsl.terrain import load_terrain, parse_terrain

MINIMAL = """\
description = "a test floor"
friction = 0.5

[[box]]
name = "floor"
center = [0, 0, -1]
half_extents = [5, 5, 1]
"""


def errors(text: str) -> list:
    with pytest.raises(TerrainError) as info:
        parse_terrain(text, path="my.toml")
    return list(info.value.diagnostics)


def test_a_user_file_loads_by_path(tmp_path: Path) -> None:
    path = tmp_path / "mine.toml"
    path.write_text(MINIMAL)
    terrain = load_terrain(path)
    assert terrain.name == "mine" and terrain.seed == 0
    assert terrain.boxes[0].half_extents == (5.0, 5.0, 1.0)


def test_a_missing_key_names_the_file_the_section_and_the_fix() -> None:
    (diag,) = errors(MINIMAL.replace("half_extents = [5, 5, 1]\n", ""))
    assert diag.code == "RG503" and "half_extents" in diag.message
    assert diag.span.path == "my.toml" and diag.span.line == 4  # the [[box]] header
    assert "add `half_extents = ...`" in diag.help


def test_a_wrong_type_points_at_its_line() -> None:
    (diag,) = errors(MINIMAL.replace("friction = 0.5", 'friction = "high"'))
    assert diag.code == "RG504" and diag.span.line == 2
    assert "must be a number" in diag.message


def test_an_unknown_key_lists_the_allowed_ones() -> None:
    (diag,) = errors(MINIMAL.replace('name = "floor"', 'name = "floor"\ncentre = [0, 0, 0]'))
    assert diag.code == "RG502" and diag.span.line == 6
    assert "center" in diag.help


def test_an_unknown_section_is_an_error() -> None:
    (diag,) = errors(MINIMAL + "\n[hills]\ncount = 3\n")
    assert diag.code == "RG502" and "hills" in diag.message and diag.span.line == 9


def test_toml_syntax_errors_carry_the_line() -> None:
    (diag,) = errors(MINIMAL.replace("friction = 0.5", "friction = "))
    assert diag.code == "RG501" and diag.span.line == 2


def test_all_problems_are_reported_together() -> None:
    found = errors("friction = -1\nseed = 1.5\n")
    codes = sorted(d.code for d in found)
    assert codes == ["RG503", "RG504", "RG505"]  # no description, seed not an integer, friction < 0


def test_negative_half_extents_are_rejected() -> None:
    (diag,) = errors(MINIMAL.replace("[5, 5, 1]", "[5, -5, 1]"))
    assert diag.code == "RG505" and diag.span.line == 7


def test_duplicate_box_names_are_rejected() -> None:
    with pytest.raises(TerrainError, match="repeated: floor"):
        parse_terrain(MINIMAL + MINIMAL.split("\n", 2)[2], path="dup.toml")


def test_an_unknown_terrain_name_lists_the_shipped_ones() -> None:
    with pytest.raises(TerrainError, match="Shipped terrains: flat, frozen_lake"):
        load_terrain("moon")


def test_the_seed_changes_the_random_draws_and_is_reproducible() -> None:
    text = Path(load_terrain("ridged").source).read_text()
    again = parse_terrain(text)
    other = parse_terrain(text.replace("seed = 0", "seed = 7"))
    assert again.boxes == load_terrain("ridged").boxes
    assert other.boxes[1].center != again.boxes[1].center
