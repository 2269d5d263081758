"""What the README tells a newcomer: which tests need ../shared, and what the reward means."""

from __future__ import annotations

from pathlib import Path

from shared_data import SHARED

README = Path(__file__).resolve().parents[1] / "README.md"


def test_the_readme_names_the_shared_folder_and_ci_true() -> None:
    text = README.read_text()
    assert f"../{SHARED.name}" in text and "CI=true" in text
    assert "skipped" in text


def test_the_readme_explains_the_reward_scale() -> None:
    text = README.read_text()
    assert "4.00 is standing\nstill, 6.00 is walking forward at 1 m/s" in text
