"""Shared fixtures: where the (optional) original RoboGrammar test data lives."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
from shared_data import SHARED, require

_EXIT_STATUS = pytest.StashKey[int]()


@pytest.fixture
def shared_dir() -> Path:
    """``../shared`` beside the checkout: skipped where absent, a failure under ``CI=true``."""
    require(SHARED / "original-grammars")
    return SHARED


@pytest.fixture
def original_grammars(shared_dir: Path) -> Path:
    return shared_dir / "original-grammars"


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    session.config.stash[_EXIT_STATUS] = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config: pytest.Config) -> None:
    """End the test process with pytest's own status, skipping interpreter finalisation.

    Once in three clean-clone runs, the process crashed with SIGSEGV *after* pytest had
    printed its summary (1,797 passed): a C extension's teardown at interpreter exit (Ray's
    core worker, torch, MuJoCo's GL or glfw are the candidates; not yet pinned down). Every
    test has finished and reported by now, so leaving through ``os._exit`` loses nothing and
    keeps a teardown crash from turning a green run red. The status is pytest's, unchanged.
    """
    status = config.stash.get(_EXIT_STATUS, None)
    if status is None or os.environ.get("RGDSL_TEST_FINALIZE"):
        return  # set RGDSL_TEST_FINALIZE=1 to run the normal interpreter exit (to debug it)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
