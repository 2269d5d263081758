"""The batched MPPI episode: deterministic, thread-count independent, equal to a slow loop,
and reporting divergence and exploits as invalid results."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from rgdsl.control import MPPIConfig, MPPIController, get_controller, run_episode
from rgdsl.control.mppi import MPPI, mppi_weights
from rgdsl.control.rollout import RolloutReturns, SampleRollouts
from rgdsl.control.testmodels import load_legged_robot
from rgdsl.diag import ConfigError, PluginError


class LoopRollouts:
    """Reference: one MjData per sample, mj_step in Python, reward from ``xmat``."""

    def __init__(self, model, config):
        self.model, self.config, self.steps = model, config, 0
        self.root = int(model.jnt_bodyid[0])

    def returns(self, state, warmstart, sequences):
        m, c = self.model, self.config
        out = np.empty(len(sequences))
        for k, seq in enumerate(sequences):
            d = mujoco.MjData(m)
            mujoco.mj_setState(m, d, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
            d.qacc_warmstart[:] = warmstart
            total = 0.0
            for j in range(c.horizon):
                d.ctrl[:] = seq[:, j]
                for _ in range(c.interval):
                    mujoco.mj_step(m, d)
                    mujoco.mj_kinematics(m, d)
                    rot = d.xmat[self.root].reshape(3, 3)
                    r = -2 * rot[0, 0] + 2 * rot[2, 1] + 2 * d.qvel[0]
                    total += c.discount**j * r
                    self.steps += 1
            out[k] = total
        return RolloutReturns(returns=out, diverged=np.zeros(len(out), bool))

    def close(self):
        pass


def test_batched_mppi_equals_a_numpy_loop_reference(biped, tiny, start):
    fast = run_episode(biped, start(biped), tiny)
    slow = run_episode(biped, start(biped), tiny, rollouts=LoopRollouts(biped, tiny))
    np.testing.assert_allclose(fast.controls, slow.controls, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(fast.rewards, slow.rewards, rtol=1e-9)


def test_same_seed_gives_the_same_episode(biped, tiny, start):
    a = run_episode(biped, start(biped), tiny)
    b = run_episode(biped, start(biped), tiny)
    np.testing.assert_array_equal(a.controls, b.controls)
    assert a.mean_reward == b.mean_reward


def test_result_does_not_depend_on_the_thread_count(quadruped, tiny, start):
    one = run_episode(quadruped, start(quadruped), tiny)
    two = run_episode(quadruped, start(quadruped), dataclasses.replace(tiny, nthread=2))
    three = run_episode(quadruped, start(quadruped), dataclasses.replace(tiny, nthread=3))
    np.testing.assert_array_equal(one.controls, two.controls)
    np.testing.assert_array_equal(one.controls, three.controls)
    assert one.mean_reward == two.mean_reward == three.mean_reward


def test_another_seed_gives_another_episode(biped, tiny, start):
    a = run_episode(biped, start(biped), tiny)
    b = run_episode(biped, start(biped), dataclasses.replace(tiny, seed=1))
    assert not np.array_equal(a.controls, b.controls)


def test_episode_reports_shapes_steps_and_a_plausible_reward(quadruped, tiny, start):
    r = run_episode(quadruped, start(quadruped), tiny)
    assert r.valid and r.reason == ""
    assert r.controls.shape == (tiny.episode, quadruped.nu)
    assert r.rewards.shape == (tiny.episode * tiny.interval,)
    # counted while it ran; by hand for tiny: rollouts of 4 x 16 = 64 sim steps, 8 warm-up
    # (512) + 3 updates of 4 (768) + the episode's 3 x 16 (48) = 1,328
    assert r.sim_steps == 1_328
    assert r.mean_reward == pytest.approx(r.rewards.mean())
    assert 3.0 < r.mean_reward < 6.0


def test_rollout_from_state_and_warmstart_reproduces_mj_step(quadruped, tiny, start):
    data = mujoco.MjData(quadruped)
    mujoco.mj_setState(quadruped, data, start(quadruped), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    mujoco.mj_step(quadruped, data, 7)
    state = np.empty_like(start(quadruped))
    mujoco.mj_getState(quadruped, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    seq = np.random.default_rng(0).normal(size=(1, quadruped.nu, tiny.horizon))
    with SampleRollouts(quadruped, tiny, 2) as pool:
        states = pool.states(state, data.qacc_warmstart.copy(), seq).copy()
    expected = np.empty_like(states[0])
    for s in range(len(expected)):
        data.ctrl[:] = seq[0, :, s // tiny.interval]
        mujoco.mj_step(quadruped, data)
        mujoco.mj_getState(quadruped, data, expected[s], mujoco.mjtState.mjSTATE_FULLPHYSICS)
    np.testing.assert_array_equal(states[0], expected)


def test_weights_favour_the_best_return_and_drop_diverged_samples():
    w = mppi_weights(np.array([1.0, 3.0, -np.inf, 2.0]), kappa=1.0)
    np.testing.assert_allclose(w, [np.exp(-2), 1.0, 0.0, np.exp(-1)])


def test_plan_is_the_weighted_mean_of_full_sequences_then_shifts(tiny):
    class Fixed:
        steps = 0

        def returns(self, state, warmstart, seqs):
            return RolloutReturns(np.array([0.0, np.log(3.0)]), np.zeros(2, bool))

    mppi = MPPI(1, tiny, Fixed())
    mppi.plan[:] = 1.0
    assert mppi.update(np.zeros(1), np.zeros(1), 2)
    assert mppi.seed == tiny.seed + 2
    first = mppi.plan.copy()
    action = mppi.advance()
    np.testing.assert_array_equal(action, first[:, 0])
    np.testing.assert_array_equal(mppi.plan[:, :-1], first[:, 1:])
    assert mppi.plan[0, -1] == 0.0 and mppi.history[0, -1] == action[0]


def test_blow_up_is_an_invalid_result_not_an_exception(tiny, start, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its instability warnings to ./MUJOCO_LOG.TXT
    model = load_legged_robot(2, 1, kp=1e12, force=None)
    r = run_episode(model, start(model), tiny)
    assert not r.valid and "diverged" in r.reason
    assert np.isnan(r.mean_reward)
    assert r.diverged_samples > 0


def test_mean_above_the_result_bound_is_invalid(biped, tiny, start):
    r = run_episode(biped, start(biped), dataclasses.replace(tiny, result_bound=3.0))
    assert not r.valid and "result_bound" in r.reason


def test_a_model_with_another_timestep_is_refused(tiny, start):
    model = load_legged_robot(2, 1)
    model.opt.timestep = 0.01
    with pytest.raises(ConfigError, match="timestep"):
        run_episode(model, start(model), tiny)


def test_progress_is_reported_per_control_step(biped, tiny, start):
    seen = []
    run_episode(biped, start(biped), tiny, progress=lambda d, t: seen.append((d, t)))
    assert seen == [(j + 1, tiny.episode) for j in range(tiny.episode)]


def test_mppi_is_found_by_name_and_seed_overrides_config(biped, tiny, start):
    controller = get_controller("mppi")
    assert isinstance(controller, MPPIController)
    a = controller.optimise(biped, start(biped), config=tiny, seed=4)
    b = run_episode(biped, start(biped), dataclasses.replace(tiny, seed=4))
    np.testing.assert_array_equal(a.controls, b.controls)


def test_unknown_controller_lists_the_installed_ones():
    with pytest.raises(PluginError, match=r"Available: .*mppi"):
        get_controller("ilqr")


def test_mppi_makes_the_test_quadruped_walk_forward(quadruped, start):
    """Standing still scores 4.0; a few MPPI updates must already move it toward +x."""
    config = dataclasses.replace(
        MPPIConfig(), episode=12, first_samples=32, samples=16, nthread=2, seed=0
    )
    result = run_episode(quadruped, start(quadruped), config)
    assert result.valid and result.mean_reward > 4.1


def test_chunked_rollouts_score_like_one_batch(quadruped, tiny, start):
    seqs = np.random.default_rng(1).normal(0, 0.2, (10, quadruped.nu, tiny.horizon))
    state, warm = start(quadruped), np.zeros(quadruped.nv)
    with SampleRollouts(quadruped, tiny, 1) as whole, SampleRollouts(quadruped, tiny, 2) as parts:
        parts.max_batch = 3
        np.testing.assert_array_equal(
            whole.returns(state, warm, seqs).returns, parts.returns(state, warm, seqs).returns
        )
