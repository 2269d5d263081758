"""An unknown unit is answered with a unit of the attribute's own dimension."""

from __future__ import annotations

from pathlib import Path

import pytest

from rgdsl.lang import check_file

ROOT = Path(__file__).resolve().parents[2]


def _unit_help(tmp_path: Path, old: str, new: str) -> str | None:
    text = (ROOT / "grammars" / "standard.rg").read_text()
    assert old in text
    path = tmp_path / "g.rg"
    path.write_text(text.replace(old, new, 1))
    [diag] = [d for d in check_file(path) if d.code == "RG206"]
    return diag.help


def test_a_mass_unit_on_a_radius_is_not_answered_with_a_density(tmp_path: Path) -> None:
    hint = _unit_help(tmp_path, "radius: 0.045 m", "radius: 2 kg")
    assert hint == "'radius' is a length (m, cm, mm)"


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ("density: 3 kg/m", "density: 3 kg", "did you mean 'kg/m'?"),
        ("radius: 0.045 m", "radius: 0.045 mn", "did you mean 'm'?"),
    ],
)
def test_a_near_miss_of_the_right_dimension_is_suggested(
    tmp_path: Path, old: str, new: str, expected: str
) -> None:
    assert _unit_help(tmp_path, old, new) == expected
