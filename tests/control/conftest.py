"""Fixtures of the control tests: small hand-written robots and tiny configs."""

from __future__ import annotations

import dataclasses

import pytest

from rgdsl.control import MPPIConfig, get_profile
from rgdsl.control.testmodels import initial_state, load_legged_robot


@pytest.fixture(scope="session")
def biped():
    """Two legs of one hinge each (nu = 2): the cheapest model that can walk."""
    return load_legged_robot(2, 1)


@pytest.fixture(scope="session")
def quadruped():
    """Four legs of two hinges each (nu = 8)."""
    return load_legged_robot(4, 2)


@pytest.fixture
def tiny() -> MPPIConfig:
    return dataclasses.replace(get_profile("tiny"), nthread=1)


@pytest.fixture
def start():
    return initial_state
