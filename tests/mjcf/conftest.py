"""Fixtures for the MJCF tests: hand-built robots and, when the toolchain has them, real designs."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import robots  # noqa: E402

FROZEN_LAKE = robots.FROZEN_LAKE


@pytest.fixture
def quadruped():
    return robots.quadruped()


@pytest.fixture(scope="session")
def standard_grammar():
    """The shipped standard grammar: a grammar that does not load fails these tests."""
    from rgdsl.lang import load_grammar

    return load_grammar("standard")


@pytest.fixture(scope="session")
def frozen_lake_robot(standard_grammar):
    from rgdsl.derive import replay, replay_indices
    from rgdsl.robot.build import build_robot

    return build_robot(replay(standard_grammar, replay_indices(standard_grammar, FROZEN_LAKE)))


@pytest.fixture
def frozen_lake_design(tmp_path, standard_grammar) -> Path:
    """A design file of the FrozenLake design, as `rgc derive -o` writes it."""
    from rgdsl.derive import replay_indices
    from rgdsl.derive.designfile import save_design

    path = tmp_path / "frozen_lake.json"
    save_design(path, standard_grammar, replay_indices(standard_grammar, FROZEN_LAKE))
    return path
