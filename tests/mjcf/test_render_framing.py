"""Render framing: the whole robot is in view, and no band of the frame is empty background."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import robots

from rgdsl.mjcf.render import RenderConfig, fitted_distance


def _chain(n: int):
    """A straight robot of ``n`` body segments, 0.15 m each, joined end to end."""
    from rgdsl.robot.model import Robot

    links = [robots.link(0, -1, kind="body")]
    links += [robots.link(i, i - 1, kind="body", joint="fixed") for i in range(1, n)]
    return Robot(tuple(links))


def _posed(robot):
    import mujoco

    from rgdsl.exec.evaluate import build_model

    model = build_model(robot, "flat")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def _all_in_view(model, data, config: RenderConfig) -> bool:
    """Every robot geom's bounding sphere lies inside the tracking camera's view cone."""
    import mujoco

    root = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "link0")
    lookat = data.subtree_com[root]
    az, el = np.radians(config.azimuth), np.radians(config.elevation)
    forward = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    eye = lookat - fitted_distance(model, data, config) * forward
    half_fovy = np.radians(model.vis.global_.fovy) / 2
    half_fov = min(half_fovy, np.arctan(np.tan(half_fovy) * config.width / config.height))
    robot = model.geom_bodyid > 0
    for centre, radius in zip(data.geom_xpos[robot], model.geom_rbound[robot], strict=True):
        to = centre - eye
        dist = np.linalg.norm(to)
        angle = np.arccos(np.clip(to @ forward / dist, -1, 1))
        if angle + np.arcsin(min(1.0, radius / dist)) > half_fov:
            return False
    return True


@pytest.mark.parametrize("segments", [1, 8, 20])
def test_the_fitted_camera_sees_the_whole_robot(segments: int) -> None:
    model, data = _posed(_chain(segments))
    assert _all_in_view(model, data, RenderConfig())


def test_a_long_robot_is_seen_from_further_away() -> None:
    short = fitted_distance(*_posed(_chain(2)), RenderConfig())
    long = fitted_distance(*_posed(_chain(20)), RenderConfig())
    assert short == pytest.approx(1.2) and long > 2 * short


@pytest.fixture(scope="module")
def gl() -> str:
    """The offscreen GL backend that works here; skips the test where none does."""
    from rgdsl.mjcf.render import GL_BACKENDS, _probe

    for backend in GL_BACKENDS:
        if _probe(backend):
            return backend
    pytest.skip("no offscreen OpenGL backend (install libegl1 libgl1-mesa-dri or libosmesa6)")


def test_a_still_has_no_black_band_at_top_or_bottom(
    gl: str, frozen_lake_design: Path, tmp_path: Path
) -> None:
    import imageio.v3 as iio

    env = {**os.environ, "MUJOCO_GL": gl}  # a fresh process: MuJoCo reads it once, at import
    args = ["render", str(frozen_lake_design), "-o", "still.png", "--width", "160"]
    command = [sys.executable, "-m", "rgdsl.cli.main", *args, "--height", "120"]
    done = subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, timeout=240)
    assert done.returncode == 0, done.stderr
    image = iio.imread(tmp_path / "still.png")
    row_brightness = image.max(axis=2).max(axis=1)
    assert row_brightness.min() > 20, "a row of the image is black background"
