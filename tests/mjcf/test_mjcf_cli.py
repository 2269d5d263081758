"""`rgc export`, `rgc render` and `rgc terrains` from the command line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.lang import load_grammar


def run(*args: str):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def test_terrains_lists_names_with_descriptions() -> None:
    result = run("terrains")
    assert result.exit_code == 0
    lines = result.output.splitlines()
    assert [line.split()[0] for line in lines] == [
        "flat",
        "frozen_lake",
        "gap",
        "ridged",
        "stepped",
        "wall",
    ]
    assert "horizon 32" in lines[-1]


def test_export_writes_mjcf_that_mujoco_loads(frozen_lake_design: Path, tmp_path: Path) -> None:
    out = tmp_path / "robot.xml"
    result = run("export", str(frozen_lake_design), "--terrain", "ridged", "-o", str(out))
    assert result.exit_code == 0, result.output
    model = mujoco.MjModel.from_xml_string(out.read_text())
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "terrain_ridge0") >= 0


def test_export_robot_only_has_no_terrain(frozen_lake_design: Path) -> None:
    result = run("export", str(frozen_lake_design), "--robot-only")
    assert result.exit_code == 0
    assert "terrain_" not in result.output and "<actuator>" in result.output


def test_export_with_an_unknown_terrain_is_a_one_line_error(frozen_lake_design: Path) -> None:
    result = CliRunner().invoke(main, ["export", str(frozen_lake_design), "--terrain", "moon"])
    assert result.exit_code == 1
    assert "Shipped terrains" in result.output


@pytest.fixture(scope="module")
def gl() -> str:
    """The offscreen GL backend that works here; skips the test where none does."""
    from rgdsl.mjcf.render import GL_BACKENDS, _probe

    for backend in GL_BACKENDS:
        if _probe(backend):
            return backend
    pytest.skip("no offscreen OpenGL backend (install libegl1 libgl1-mesa-dri or libosmesa6)")


def _result(controls: list) -> str:
    """An evaluation result file as `rgc eval -o` writes it, with these controls."""
    from rgdsl.exec import EvalResult

    data = EvalResult(reward=4.0, valid=True, terrain="flat").to_dict()
    return json.dumps({**data, "controls": controls})


def rgc_subprocess(
    *args: str, cwd: Path, backend: str | None = None
) -> subprocess.CompletedProcess:
    """Run rgc in a fresh process (MuJoCo reads MUJOCO_GL once, at import).

    Without ``backend`` MUJOCO_GL is unset, so rgc must pick a backend itself.
    """
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    if backend is not None:
        env["MUJOCO_GL"] = backend
    return subprocess.run(
        [sys.executable, "-m", "rgdsl.cli.main", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=240,
    )


def test_render_writes_an_image_and_a_gif_of_a_control_sequence(
    gl, frozen_lake_design: Path, tmp_path: Path, frozen_lake_robot
) -> None:
    import imageio.v3 as iio

    controls = tmp_path / "result.json"
    controls.write_text(_result([[0.2] * frozen_lake_robot.dof] * 3))
    result = rgc_subprocess(
        "render",
        str(frozen_lake_design),
        "--terrain",
        "flat",
        "-o",
        "robot.png",
        "--video",
        "gait.gif",
        "--controls",
        str(controls),
        "--width",
        "96",
        "--height",
        "64",
        "--fps",
        "15",
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    image = iio.imread(tmp_path / "robot.png")
    assert image.shape == (64, 96, 3) and image.std() > 1.0  # not a blank frame
    frames = iio.imread(tmp_path / "gait.gif", index=None)
    assert len(frames) == 4  # 3 x 16 steps = 0.2 s at 15 fps, plus the first frame


def test_render_rejects_a_malformed_controls_file(
    gl, frozen_lake_design: Path, tmp_path: Path
) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"inputs": []}))  # not what `rgc eval -o` writes
    result = rgc_subprocess(
        "render",
        str(frozen_lake_design),
        "-o",
        "x.png",
        "--video",
        "v.gif",
        "--controls",
        str(bad),
        "--width",
        "32",
        "--height",
        "32",
        cwd=tmp_path,
        backend=gl,
    )
    assert result.returncode == 1 and "not an rgdsl evaluation result" in result.stderr
    assert "rgc eval -o FILE" in result.stderr and "Traceback" not in result.stderr


def test_export_can_write_a_provenance_map(frozen_lake_design: Path, tmp_path: Path) -> None:
    out = tmp_path / "provenance.json"
    result = run("export", str(frozen_lake_design), "--robot-only", "--provenance", str(out))
    assert result.exit_code == 0
    mapping = json.loads(out.read_text())
    assert mapping["geom0"]["type_name"] == "body_segment" and mapping["geom0"]["link"] == 0
    # one motor per hinge: the FrozenLake design's 10 degrees of freedom, links 1 and 5-13
    # (links 0, 2-4 are the front segment, its limb mounts and a rigidly fixed segment)
    motors = sorted((k for k in mapping if k.startswith("motor")), key=lambda k: int(k[5:]))
    assert motors == [f"motor{k}" for k in (1, *range(5, 14))]
    rules = {r.name for r in load_grammar("standard").rules}
    for name in motors:
        assert mapping[name]["link"] == int(name[5:]) and mapping[name]["rule"] in rules
    # the hinge between the first two segments came from the second segment's rule
    assert mapping["motor1"]["rule"] == "append_body" and mapping["motor1"]["step"] == 2


def test_render_refuses_ragged_controls_before_writing_anything(
    gl, frozen_lake_design: Path, tmp_path: Path
) -> None:
    bad = tmp_path / "ragged.json"
    bad.write_text(_result([[0.1, 0.2], [0.3]]))
    result = rgc_subprocess(
        "render", str(frozen_lake_design), "-o", "x.png", "--video", "v.gif",
        "--controls", str(bad), "--width", "32", "--height", "32",
        cwd=tmp_path, backend=gl,
    )  # fmt: skip
    assert result.returncode == 1 and "every row as long as the others" in result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "x.png").exists()


def test_render_refuses_a_video_too_large_to_hold_before_writing_anything(
    gl, frozen_lake_design: Path, tmp_path: Path
) -> None:
    result = rgc_subprocess(
        "render", str(frozen_lake_design), "-o", "x.png", "--video", "v.gif",
        "--seconds", "100000", "--width", "1024", "--height", "1024",
        cwd=tmp_path, backend=gl,
    )  # fmt: skip
    assert result.returncode == 1 and "GiB limit" in result.stderr
    assert not (tmp_path / "x.png").exists()
