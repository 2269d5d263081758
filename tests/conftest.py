"""Shared fixtures: where the (optional) original RoboGrammar test data lives."""

from __future__ import annotations

from pathlib import Path

import pytest
from shared_data import SHARED, require


@pytest.fixture
def shared_dir() -> Path:
    """``../shared`` beside the checkout: skipped where absent, a failure under ``CI=true``."""
    require(SHARED / "original-grammars")
    return SHARED


@pytest.fixture
def original_grammars(shared_dir: Path) -> Path:
    return shared_dir / "original-grammars"
