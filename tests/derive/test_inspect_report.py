"""``rgc inspect``'s table: every column has a header, and the body-mass rule is visible."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner
from derive_fixtures import FROZEN_LAKE, compiled_standard
from rgdsl.cli.main import main


@pytest.fixture
def design(tmp_path: Path) -> Path:
    compiled_standard()
    path = tmp_path / "frozen.json"
    args = ["derive", "standard", "--indices", ",".join(map(str, FROZEN_LAKE)), "-o", str(path)]
    assert CliRunner().invoke(main, args).exit_code == 0
    return path


def _table(design: Path) -> list[str]:
    result = CliRunner().invoke(main, ["inspect", str(design)], catch_exceptions=False)
    assert result.exit_code == 0
    return result.output.splitlines()


def test_every_column_of_the_link_table_has_a_header(design: Path) -> None:
    lines = _table(design)
    header = lines[2]
    mirrored_row = lines[6]  # link 3: every column filled, the mirror flag included
    assert len(header.split()) == len(mirrored_row.split())
    assert header.split()[-1] == "symbol"


def test_body_links_show_nominal_and_normalised_mass(design: Path) -> None:
    lines = _table(design)
    body_row = lines[3]  # the root: a 0.15 m, 3 kg/m body segment, one of four
    assert "0.1125  0.4500*" in body_row
    assert any(line.startswith("* body-mass normalisation: links 0, 1, 4, 7") for line in lines)


def test_json_reports_which_links_were_normalised(design: Path) -> None:
    out = CliRunner().invoke(main, ["inspect", str(design), "--json"]).output
    rows = json.loads(out)["per_link"]
    assert [row["index"] for row in rows if row["normalised"]] == [0, 1, 4, 7]
    limb = rows[2]
    assert not limb["normalised"] and limb["mass"] == limb["nominal_mass"] == pytest.approx(0.1)
    assert rows[0]["nominal_mass"] == pytest.approx(0.45)
