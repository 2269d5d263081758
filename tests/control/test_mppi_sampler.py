"""The sampler reproduces DefaultInputSampler's history/warm-start statistics."""

from __future__ import annotations

import numpy as np

from rgdsl.control import MPPIConfig
from rgdsl.control.sampler import history_period, sample_noise, sample_sequences

CONFIG = MPPIConfig()


def test_history_periods_cycle_from_nine_to_sixteen():
    assert [history_period(k, 16) for k in range(0, 32, 2)] == [*range(9, 17)] * 2


def test_wall_horizon_periods_run_from_seventeen_to_thirty_two():
    assert {history_period(k, 32) for k in range(0, 64, 2)} == set(range(17, 33))


def test_filtered_noise_std_is_0605_of_sigma():
    noise = sample_noise(0, 2000, 6, CONFIG)
    assert abs(noise.std() - 0.605) < 0.01


def test_warm_start_samples_scatter_around_the_plan_with_filtered_sigma():
    plan = np.full((3, 16), 0.3)
    seqs = sample_sequences(plan, np.zeros((3, 16)), seed=5, nsample=2000, config=CONFIG)
    odd = seqs[1::2] - plan
    assert abs(odd.mean()) < 0.005
    assert abs(odd.std() - 0.605 * 0.25) < 0.004


def test_history_samples_blend_from_plan_to_the_repeated_history():
    nu, horizon = 2, 16
    plan = np.zeros((nu, horizon))
    history = np.arange(nu * horizon, dtype=float).reshape(nu, horizon)
    quiet = MPPIConfig(history_sigma=0.0)
    seqs = sample_sequences(plan, history, seed=0, nsample=4, config=quiet)
    m = history_period(2, horizon)  # sample 2: period 10
    for j in range(horizon):
        periodic = history[:, horizon - m + j % m]
        np.testing.assert_allclose(seqs[2, :, j], (j + 1) / horizon * periodic)


def test_history_samples_have_the_history_sigma():
    history = np.zeros((4, 16))
    seqs = sample_sequences(np.zeros((4, 16)), history, seed=1, nsample=2000, config=CONFIG)
    assert abs(seqs[0::2].std() - 0.605 * 0.05) < 0.001


def test_each_sample_depends_only_on_its_own_seed():
    plan, history = np.ones((2, 16)), np.zeros((2, 16))
    few = sample_sequences(plan, history, seed=10, nsample=4, config=CONFIG)
    many = sample_sequences(plan, history, seed=10, nsample=64, config=CONFIG)
    shifted = sample_sequences(plan, history, seed=12, nsample=2, config=CONFIG)
    np.testing.assert_array_equal(few, many[:4])
    np.testing.assert_array_equal(shifted[1], many[3])


def test_noise_fills_the_matrix_column_major_then_filters():
    config = MPPIConfig(horizon=4)
    raw = np.random.default_rng(3).standard_normal((4 + 4) * 2).reshape(8, 2).T
    expected = sum(c * raw[:, i : i + 4] for i, c in enumerate(config.fir_taps))
    np.testing.assert_allclose(sample_noise(3, 1, 2, config)[0], expected)
