"""Shared fixtures: where the (optional) original RoboGrammar test data lives."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"


@pytest.fixture
def shared_dir() -> Path:
    """``../shared`` beside the checkout; tests that need it skip cleanly where it is absent."""
    if not (SHARED / "original-grammars").is_dir():
        pytest.skip("../shared/original-grammars is not available on this machine")
    return SHARED


@pytest.fixture
def original_grammars(shared_dir: Path) -> Path:
    return shared_dir / "original-grammars"
