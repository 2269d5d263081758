"""The forward speed ``rgc eval`` reports: the root's mean velocity along +x in a replay."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.diag import EvaluationError
from rgdsl.exec import build_model
from rgdsl.exec.speed import forward_speed


def test_a_uniform_push_along_x_gives_half_the_final_speed(frozen_lake) -> None:
    model = build_model(frozen_lake, "flat")
    model.opt.gravity[:] = (2.0, 0.0, 0.0)  # no weight, so no friction: a free push along +x
    steps, interval = 30, 16
    seconds = steps * interval * model.opt.timestep
    speed = forward_speed(model, np.zeros((steps, model.nu)), interval)
    assert speed == pytest.approx(2.0 * seconds / 2, rel=0.05)


def test_a_robot_left_alone_on_the_ground_has_no_speed(frozen_lake) -> None:
    model = build_model(frozen_lake, "flat")
    assert abs(forward_speed(model, np.zeros((30, model.nu)), 16)) < 0.01


def test_controls_of_the_wrong_width_are_an_evaluation_error(frozen_lake) -> None:
    model = build_model(frozen_lake, "flat")
    with pytest.raises(EvaluationError, match=r"shape \(T, 10\)"):
        forward_speed(model, np.zeros((3, 2)), 16)


def test_rgc_eval_prints_the_speed_and_the_reward_scale(standard, frozen_lake_text) -> None:
    args = ["eval", "standard", "--indices", frozen_lake_text, "--profile", "tiny", "-j", "1"]
    out = CliRunner().invoke(main, args, catch_exceptions=False).output
    [line] = [line for line in out.splitlines() if line.startswith("speed")]
    assert line.endswith("m/s forward  (reward 4.00 = standing still, 6.00 = walking at 1 m/s)")
    float(line.split()[1])  # a signed number
