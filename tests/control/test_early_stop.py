"""Early stop inside the MPPI episode: it only ends an episode, never changes one."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rgdsl.control import StopRule, run_episode
from rgdsl.diag import ConfigError


@pytest.fixture
def six(tiny):
    """The tiny profile with room to stop in: six control steps."""
    return dataclasses.replace(tiny, episode=6)


def test_a_rule_that_never_fires_leaves_the_episode_bit_identical(biped, six, start) -> None:
    plain = run_episode(biped, start(biped), six)
    watched = run_episode(biped, start(biped), six, stop=StopRule(after=1, below=-1e9))
    assert watched.stopped_at is None and plain.stopped_at is None
    assert np.array_equal(watched.rewards, plain.rewards)
    assert np.array_equal(watched.controls, plain.controls)
    assert watched.mean_reward == plain.mean_reward
    assert watched.sim_steps == plain.sim_steps


def test_a_running_reward_below_the_bar_stops_the_episode_at_its_control_step(
    biped, six, start
) -> None:
    r = run_episode(biped, start(biped), six, stop=StopRule(after=2, below=1e9))
    assert r.valid and r.stopped_at == 2
    assert r.controls.shape[0] == 2 and len(r.rewards) == 2 * six.interval


def test_a_stopped_episode_is_the_same_episode_up_to_its_stop(biped, six, start) -> None:
    plain = run_episode(biped, start(biped), six)
    stopped = run_episode(biped, start(biped), six, stop=StopRule(after=3, below=1e9))
    n = 3 * six.interval
    assert np.array_equal(stopped.controls, plain.controls[:3])
    assert np.array_equal(stopped.rewards, plain.rewards[:n])
    assert stopped.mean_reward == pytest.approx(float(plain.rewards[:n].mean()), abs=0)


def test_a_stopped_episode_costs_fewer_sim_steps(biped, six, start) -> None:
    plain = run_episode(biped, start(biped), six)
    stopped = run_episode(biped, start(biped), six, stop=StopRule(after=2, below=1e9))
    assert stopped.sim_steps < plain.sim_steps


def test_the_rule_never_judges_before_its_first_control_steps() -> None:
    rule = StopRule(after=4, below=4.01)
    assert not rule.stops(3, 0.0) and rule.stops(4, 4.0) and not rule.stops(9, 4.02)


def test_a_non_finite_running_reward_never_stops_an_episode() -> None:
    assert not StopRule(after=1, below=4.0).stops(5, float("nan"))


@pytest.mark.parametrize(("after", "below"), [(0, 4.0), (True, 4.0), (2, float("inf")), (2, "4")])
def test_a_rule_that_makes_no_sense_is_a_config_error(after, below) -> None:
    with pytest.raises(ConfigError):
        StopRule(after=after, below=below)
