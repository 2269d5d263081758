"""rgdsl.control: model-predictive control of a MuJoCo model (RoboGrammar's MPPI).

This layer takes an ``MjModel`` and a start state and knows nothing of grammars or robots.
MuJoCo is imported only when a model is actually simulated.
"""

from __future__ import annotations

from rgdsl.control.config import FIR_TAPS, MPPIConfig, apply_overrides
from rgdsl.control.early_stop import StopRule
from rgdsl.control.mppi import MPPI, MPPIController, run_episode
from rgdsl.control.profiles import PROFILES, get_profile
from rgdsl.control.protocol import (
    Controller,
    ControlResult,
    available_controllers,
    get_controller,
)
from rgdsl.control.reward import StateLayout, step_rewards
from rgdsl.control.rollout import SampleRollouts, initial_state

__all__ = [
    "FIR_TAPS",
    "MPPI",
    "PROFILES",
    "ControlResult",
    "Controller",
    "MPPIConfig",
    "MPPIController",
    "SampleRollouts",
    "StateLayout",
    "StopRule",
    "apply_overrides",
    "available_controllers",
    "get_controller",
    "get_profile",
    "initial_state",
    "run_episode",
    "step_rewards",
]
