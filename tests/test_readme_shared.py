"""The README tells a newcomer what the skipped tests need (they fail under CI=true)."""

from __future__ import annotations

from pathlib import Path

from shared_data import SHARED

README = Path(__file__).resolve().parents[1] / "README.md"


def test_the_readme_names_the_shared_folder_and_ci_true() -> None:
    text = README.read_text()
    assert f"../{SHARED.name}" in text and "CI=true" in text
    assert "skipped" in text
