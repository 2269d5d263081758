"""Where the original RoboGrammar test data lives, and what its absence means.

``../shared`` (beside the checkout) holds the original's grammar files and reference notes. A
developer's machine may lack it, and then the tests that need it skip; CI always has it, so
there (``CI=true``) its absence is a failure: sixty silent skips would hide a broken checkout.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
ORIGINALS = SHARED / "original-grammars"


def in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in {"1", "true", "yes"}


def require(path: Path) -> Path:
    """``path`` inside ``../shared``: skip without it locally, fail without it under CI."""
    if path.exists():
        return path
    message = f"{path} is not available on this machine (the tests need ../shared)"
    if in_ci():
        pytest.fail(f"{message}; CI=true, so this is a failure, not a skip", pytrace=False)
    pytest.skip(message)
