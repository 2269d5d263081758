"""MPPIConfig holds the original's constants and validates every override."""

from __future__ import annotations

import dataclasses

import pytest

from rgdsl.control import FIR_TAPS, MPPIConfig, apply_overrides, get_profile
from rgdsl.diag import ConfigError


def test_defaults_are_the_original_constants():
    c = MPPIConfig()
    assert (c.dt, c.interval, c.episode, c.horizon) == (1 / 240, 16, 128, 16)
    assert (c.first_samples, c.samples, c.kappa, c.discount) == (512, 64, 1.0, 0.99)
    assert (c.history_sigma, c.warm_sigma, c.result_bound) == (0.05, 0.25, 10.0)
    assert c.fir_taps == FIR_TAPS and len(FIR_TAPS) == 5
    assert (c.reward_dir, c.reward_up, c.reward_vel) == ((-2, 0, 0), (0, 0, 2), (2, 0, 0))


def test_paper_evaluation_takes_about_two_million_sim_steps():
    # worked by hand: a rollout is horizon 16 control steps of interval 16 sim steps = 256;
    # warm-up 512 rollouts = 131,072; 128 updates of 64 rollouts = 2,097,152; the episode
    # itself 128 x 16 = 2,048; in all 131,072 + 2,097,152 + 2,048 = 2,230,272
    assert MPPIConfig().sim_steps == 2_230_272


def test_quick_profile_is_about_ten_times_cheaper_than_paper():
    # 128 x 256 = 32,768 warm-up; 48 x 16 x 256 = 196,608 updates; 48 x 16 = 768 episode
    assert get_profile("quick").sim_steps == 230_144
    assert 2_230_272 / 230_144 == pytest.approx(9.69, abs=0.01)


def test_text_overrides_are_parsed_to_the_field_type():
    c = apply_overrides(MPPIConfig(), {"horizon": "32", "kappa": "2", "reward_vel": "3,0,0"})
    assert c.horizon == 32 and c.kappa == 2.0 and c.reward_vel == (3.0, 0.0, 0.0)


def test_nthread_accepts_none_from_text():
    assert apply_overrides(MPPIConfig(nthread=2), {"nthread": "none"}).nthread is None


def test_unknown_field_lists_the_fields():
    with pytest.raises(ConfigError, match=r"'sample' is not an MPPI config field.*samples"):
        apply_overrides(MPPIConfig(), {"sample": "3"})


def test_bad_value_type_is_a_config_error():
    with pytest.raises(ConfigError, match="'samples' must be an integer"):
        apply_overrides(MPPIConfig(), {"samples": "many"})


def test_python_replace_is_validated_too():
    with pytest.raises(ConfigError, match="'interval' must be an integer"):
        dataclasses.replace(MPPIConfig(), interval=1.5)


def test_odd_horizon_is_rejected():
    with pytest.raises(ConfigError, match="even"):
        MPPIConfig(horizon=15)


def test_dict_round_trip_keeps_every_field():
    c = MPPIConfig(samples=8, nthread=2, seed=7)
    assert MPPIConfig.from_dict(c.to_dict()) == c


def test_wall_horizon_hint_replaces_the_paper_horizon():
    assert get_profile("paper", horizon_hint=32).horizon == 32
    assert get_profile("tiny", horizon_hint=32).horizon == get_profile("tiny").horizon


def test_unknown_profile_lists_the_profiles():
    with pytest.raises(ConfigError, match="paper, quick, tiny"):
        get_profile("fast")
