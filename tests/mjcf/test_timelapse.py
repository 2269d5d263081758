"""Time-lapses of a gait (the paper's Figure 9): one replay, a camera that sees the whole path,
and the robot's instants blended faint to solid over the empty terrain."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
import robots

from rgdsl.exec import EvalResult
from rgdsl.exec.evaluate import build_model
from rgdsl.mjcf.framing import fit_distance, view_basis
from rgdsl.mjcf.render import RenderConfig, composite, fade_alphas, timelapse_camera
from rgdsl.mjcf.replay import replay, robot_geoms


def _chain(n: int):
    from rgdsl.robot.model import Robot

    links = [robots.link(0, -1, kind="body")]
    links += [robots.link(i, i - 1, kind="body", joint="fixed") for i in range(1, n)]
    return Robot(tuple(links))


def _gait(model, steps: int = 30) -> np.ndarray:
    """Large swinging joint targets: the robot moves, tumbles and stretches."""
    t = np.arange(steps)[:, None]
    return 1.2 * np.sin(0.7 * t + np.arange(model.nu)[None, :])


def _scene_camera(model, camera, config: RenderConfig):
    """Where MuJoCo itself puts ``camera`` (no OpenGL needed): position, forward, up."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    scene = mujoco.MjvScene(model, maxgeom=1000)
    mujoco.mjv_updateScene(
        model,
        data,
        mujoco.MjvOption(),
        None,
        camera,
        mujoco.mjtCatBit.mjCAT_ALL,
        scene,
    )
    eye = np.mean([c.pos for c in scene.camera], axis=0)
    forward = np.asarray(scene.camera[0].forward)
    up = np.asarray(scene.camera[0].up)
    return eye, forward, up


def _projected(points, eye, forward, up, fovy: float, aspect: float) -> np.ndarray:
    """Points in normalised image coordinates: inside the picture when both are in [-1, 1]."""
    right = np.cross(forward, up)
    rel = np.asarray(points) - eye
    depth = rel @ forward
    tan_y = np.tan(np.radians(fovy) / 2)
    return np.stack(
        [(rel @ right) / (depth * tan_y * aspect), (rel @ up) / (depth * tan_y)], axis=1
    )


# -- framing ---------------------------------------------------------------------------------


def test_the_view_basis_is_mujocos_own_camera(frozen_lake_robot) -> None:
    model = build_model(frozen_lake_robot, "flat")
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = (0.3, -0.2, 0.1)
    camera.azimuth, camera.elevation, camera.distance = 73.0, -28.0, 2.5
    eye, forward, up = _scene_camera(model, camera, RenderConfig())
    mine_forward, mine_up, _ = view_basis(73.0, -28.0)
    assert np.allclose(forward, mine_forward, atol=1e-5) and np.allclose(up, mine_up, atol=1e-5)
    assert np.allclose(eye, np.array([0.3, -0.2, 0.1]) - 2.5 * mine_forward, atol=1e-4)


@pytest.mark.parametrize("seed", range(5))
def test_the_fitted_distance_is_the_least_that_keeps_every_point_in_the_frustum(
    seed: int,
) -> None:
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(40, 3)) * rng.uniform(0.2, 3.0, size=3)
    lookat = points.mean(axis=0)
    view = {"azimuth": 90.0, "elevation": -30.0, "fovy": 45.0, "aspect": 16 / 9}
    distance = fit_distance(points, np.zeros(len(points)), lookat, margin=1.0, **view)
    forward, up, _ = view_basis(view["azimuth"], view["elevation"])

    def worst(d: float) -> float:
        xy = _projected(points, lookat - d * forward, forward, up, view["fovy"], view["aspect"])
        return float(np.abs(xy).max())

    assert worst(distance) == pytest.approx(1.0, abs=1e-9)  # one point on the edge
    assert worst(0.97 * distance) > 1.0  # any closer and it leaves the picture


# -- replay ----------------------------------------------------------------------------------


def test_replay_keeps_the_states_a_plain_simulation_passes_through(frozen_lake_robot) -> None:
    model = build_model(frozen_lake_robot, "flat")
    controls = _gait(model, 6)
    episode = replay(model, [0, 40, 95], controls=controls, control_interval=16)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    seen = {}
    for step in range(96):
        if step in (0, 40, 95):
            seen[step] = np.empty(mujoco.mj_stateSize(model, spec))
            mujoco.mj_getState(model, data, seen[step], spec)
        data.ctrl[:] = controls[min(step // 16, len(controls) - 1)]
        mujoco.mj_step(model, data)
    for k, step in enumerate(episode.steps):
        assert np.array_equal(episode.states[k], seen[step])


def test_replay_bounds_every_link_at_every_step_not_only_the_pictured_ones(
    frozen_lake_robot,
) -> None:
    model = build_model(frozen_lake_robot, "flat")
    controls = _gait(model, 10)
    episode = replay(model, [0, 160], controls=controls, control_interval=16)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geoms = robot_geoms(model)
    low, high = np.full(3, np.inf), np.full(3, -np.inf)
    for step in range(161):
        mujoco.mj_forward(model, data)
        radius = model.geom_rbound[geoms][:, None]
        low = np.minimum(low, (data.geom_xpos[geoms] - radius).min(axis=0))
        high = np.maximum(high, (data.geom_xpos[geoms] + radius).max(axis=0))
        data.ctrl[:] = controls[min(step // 16, len(controls) - 1)]
        mujoco.mj_step(model, data)
    assert np.allclose(episode.low, low) and np.allclose(episode.high, high)
    assert (episode.high - episode.low).max() > 0.3  # the robot did move about


@pytest.mark.parametrize("segments", [3, 20])
def test_the_timelapse_camera_sees_every_link_at_every_step(
    frozen_lake_robot, segments: int
) -> None:
    """Checked through MuJoCo's own camera pose, so the framing formulas are not their own
    judge; a 20-segment chain (3 m long) is not cropped."""
    config = RenderConfig(width=320, height=120, azimuth=90.0, elevation=-30.0)
    for robot in (frozen_lake_robot, _chain(segments)):
        model = build_model(robot, "ridged")
        controls = _gait(model, 12) if model.nu else None
        steps = list(range(0, 12 * 16 + 1, 8))
        episode = replay(model, steps, controls=controls, control_interval=16)
        camera = timelapse_camera(model, episode, config)
        eye, forward, up = _scene_camera(model, camera, config)
        data = mujoco.MjData(model)
        geoms = robot_geoms(model)
        for state in episode.states:
            mujoco.mj_setState(model, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
            mujoco.mj_forward(model, data)
            xy = _projected(
                data.geom_xpos[geoms], eye, forward, up, model.vis.global_.fovy, 320 / 120
            )
            assert np.abs(xy).max() < 1.0


# -- compositing -----------------------------------------------------------------------------


def test_instants_fade_in_from_faint_to_opaque() -> None:
    alphas = fade_alphas(5)
    assert alphas[0] == pytest.approx(0.25) and alphas[-1] == 1.0
    assert np.all(np.diff(alphas) > 0)
    assert fade_alphas(1).tolist() == [1.0]


def test_later_instants_sit_on_top_and_the_terrain_shows_elsewhere() -> None:
    background = np.full((4, 6, 3), 200, dtype=np.uint8)
    early = np.zeros((4, 6, 3), dtype=np.uint8)
    late = np.full((4, 6, 3), 100, dtype=np.uint8)
    early_mask = np.zeros((4, 6), bool)
    early_mask[:, :3] = True
    late_mask = np.zeros((4, 6), bool)
    late_mask[:, 2:4] = True
    out = composite(background, [(early, early_mask), (late, late_mask)])
    assert out[0, 0].tolist() == [150] * 3  # 25 % black over the terrain
    assert out[0, 2].tolist() == [100] * 3  # the last instant is opaque, on top
    assert out[0, 5].tolist() == [200] * 3  # no robot: the terrain, untouched


# -- the command -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def gl() -> str:
    from rgdsl.mjcf.render import GL_BACKENDS, _probe

    for backend in GL_BACKENDS:
        if _probe(backend):
            return backend
    pytest.skip("no offscreen OpenGL backend (install libegl1 libgl1-mesa-dri or libosmesa6)")


def _result_file(path: Path, robot, terrain: str) -> Path:
    model = build_model(robot, terrain)
    result = EvalResult(reward=4.5, valid=True, terrain=terrain, controls=_gait(model, 8))
    path.write_text(result.to_json())
    return path


def _rgc(*args: str, cwd: Path, gl: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "MUJOCO_GL": gl}
    command = [sys.executable, "-m", "rgdsl.cli.main", *args]
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=240)


def test_render_writes_a_timelapse_of_the_replayed_episode(
    gl: str, frozen_lake_design: Path, frozen_lake_robot, tmp_path: Path
) -> None:
    import imageio.v3 as iio

    result = _result_file(tmp_path / "result.json", frozen_lake_robot, "ridged")
    done = _rgc(
        "render", str(frozen_lake_design), "--controls", str(result), "--timelapse",
        "strip.png", "--frames", "4", "--width", "160", "--height", "90", "-o", "still.png",
        cwd=tmp_path, gl=gl,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    strip = iio.imread(tmp_path / "strip.png")
    still = iio.imread(tmp_path / "still.png")
    assert strip.shape == (90, 160, 3) and strip.std() > 5.0
    assert "4 instants over 0.53 s" in done.stderr  # 8 rows x 16 steps at 240 Hz
    assert "optimised on" not in done.stderr  # replayed on the result's own terrain
    assert not np.array_equal(strip[:, :, 0], still[:, :, 0])


def test_render_says_when_controls_are_replayed_on_another_terrain(
    gl: str, frozen_lake_design: Path, frozen_lake_robot, tmp_path: Path
) -> None:
    result = _result_file(tmp_path / "result.json", frozen_lake_robot, "ridged")
    done = _rgc(
        "render", str(frozen_lake_design), "--controls", str(result), "--terrain", "flat",
        "--width", "32", "--height", "32", cwd=tmp_path, gl=gl,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "optimised on 'ridged' and are replayed on 'flat'" in done.stderr


def test_render_refuses_an_invalid_result_that_has_no_controls(
    frozen_lake_design: Path, tmp_path: Path
) -> None:
    from click.testing import CliRunner
    from rgdsl.cli.main import main

    bad = tmp_path / "invalid.json"
    bad.write_text(EvalResult(reward=None, valid=False, reason="diverged").to_json())
    args = ["render", str(frozen_lake_design), "--controls", str(bad), "--timelapse", "t.png"]
    result = CliRunner().invoke(main, args, catch_exceptions=False)
    assert result.exit_code == 1
    assert "no controls to replay (it is invalid: diverged)" in result.output
    assert not (tmp_path / "t.png").exists()


def test_render_refuses_controls_of_another_design_before_writing_anything(
    gl: str, frozen_lake_design: Path, tmp_path: Path
) -> None:
    other = tmp_path / "other.json"
    other.write_text(json.dumps({**EvalResult(reward=4.0, valid=True).to_dict(),
                                 "controls": [[0.0, 0.1]] * 3}))  # fmt: skip
    done = _rgc(
        "render", str(frozen_lake_design), "--controls", str(other), "--timelapse", "t.png",
        "-o", "s.png", "--width", "32", "--height", "32", cwd=tmp_path, gl=gl,
    )  # fmt: skip
    assert done.returncode == 1 and "has 2 control(s) per step" in done.stderr
    assert "Traceback" not in done.stderr
    assert not (tmp_path / "s.png").exists() and not (tmp_path / "t.png").exists()


def test_render_refuses_a_timelapse_too_long_to_replay_before_writing_anything(
    frozen_lake_design: Path, tmp_path: Path
) -> None:
    from click.testing import CliRunner
    from rgdsl.cli.main import main

    out = tmp_path / "s.png"
    args = ["render", str(frozen_lake_design), "--timelapse", str(tmp_path / "t.png")]
    args += ["--seconds", "5000", "-o", str(out)]
    result = CliRunner().invoke(main, args, catch_exceptions=False)
    assert result.exit_code == 1 and "more than 600 s of simulation" in result.output
    assert not out.exists()


def test_a_videos_tracking_camera_stands_back_for_the_robots_largest_pose(
    frozen_lake_robot,
) -> None:
    from rgdsl.mjcf.render import _camera, fitted_distance

    model = build_model(frozen_lake_robot, "flat")
    config = RenderConfig(width=160, height=120)
    episode = replay(model, range(0, 12 * 16 + 1, 8), controls=_gait(model, 12))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    distance = _camera(model, config, data, reach=episode.reach).distance
    needed = []
    for state in episode.states:
        mujoco.mj_setState(model, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        mujoco.mj_forward(model, data)
        needed.append(fitted_distance(model, data, config))
    assert distance >= max(needed) - 1e-9  # every pictured pose fits
    assert distance > needed[0]  # the start pose alone would have framed it too tightly
