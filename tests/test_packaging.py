"""The wheel carries what an installed rgdsl finds by name: grammars, terrains, lark files."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel_names(tmp_path_factory: pytest.TempPathFactory) -> set[str]:
    out = tmp_path_factory.mktemp("wheel")
    cmd = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q"]
    result = subprocess.run([*cmd, "-w", str(out), str(REPO)], capture_output=True, text=True)
    if result.returncode != 0:
        pytest.skip(f"could not build a wheel here: {result.stderr.strip()[-300:]}")
    (wheel,) = out.glob("rgdsl-*.whl")
    with zipfile.ZipFile(wheel) as zf:
        return set(zf.namelist())


def test_every_shipped_grammar_is_in_the_wheel(wheel_names: set[str]) -> None:
    shipped = {f"rgdsl/grammars/{p.name}" for p in (REPO / "grammars").glob("*.rg")}
    assert shipped and shipped <= wheel_names


def test_every_shipped_terrain_is_in_the_wheel(wheel_names: set[str]) -> None:
    shipped = {f"rgdsl/terrains/{p.name}" for p in (REPO / "terrains").glob("*.toml")}
    assert len(shipped) >= 6 and shipped <= wheel_names


def test_the_cli_and_the_language_grammar_are_in_the_wheel(wheel_names: set[str]) -> None:
    assert {"rgdsl/cli/main.py", "rgdsl/lang/rg.lark"} <= wheel_names


def test_every_library_package_is_in_the_wheel(wheel_names: set[str]) -> None:
    packages = {str(p.parent.relative_to(REPO)) for p in (REPO / "rgdsl").rglob("__init__.py")}
    missing = {p for p in packages if f"{p}/__init__.py" not in wheel_names}
    assert not missing, f"add these to [tool.setuptools] packages: {sorted(missing)}"


def test_every_explain_page_is_in_the_wheel(wheel_names: set[str]) -> None:
    pages = {
        f"rgdsl/lang/explanations/{p.name}"
        for p in (REPO / "rgdsl" / "lang" / "explanations").glob("*.md")
    }
    assert pages and pages <= wheel_names
