"""A self-colliding design can be looked at: render/export on request, links named by origin."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

#: a standard-grammar design whose legs pass through each other at the start pose
COLLIDING = (
    "make_robot,make_body_with_legs,make_acute_lift_limb_joint,make_fixed_body_joint,end_tail,"
    "append_limb_link,make_swing_limb_joint,end_limb,make_long_limb_link,"
    "make_normal_limb_link,end_head"
)
FIRST_PAIR = (
    "link 3 (long_limb_link, created by rule 'make_body_with_legs') with link 6 "
    "(normal_limb_link, created by rule 'append_limb_link', mirrored)"
)


@pytest.fixture
def colliding(tmp_path: Path, standard_grammar) -> Path:
    path = tmp_path / "colliding.json"
    args = ["derive", "standard", "--rules", COLLIDING, "-o", str(path)]
    assert CliRunner().invoke(main, args).exit_code == 0
    return path


def test_collisions_name_links_by_component_type_and_rule(colliding: Path) -> None:
    result = CliRunner().invoke(main, ["export", str(colliding)])
    assert result.exit_code == 1
    assert FIRST_PAIR in result.output


@pytest.mark.parametrize("command", ["export", "render"])
def test_both_refusals_mention_allow_invalid(colliding: Path, command: str, tmp_path) -> None:
    result = CliRunner().invoke(main, [command, str(colliding), "-o", str(tmp_path / "x.png")])
    assert result.exit_code == 1
    assert "rgc render --allow-invalid" in result.output
    assert "rgc export --allow-invalid" in result.output
    assert not (tmp_path / "x.png").exists()


def test_export_allow_invalid_still_writes_the_model(colliding: Path, tmp_path: Path) -> None:
    out = tmp_path / "c.xml"
    result = CliRunner().invoke(main, ["export", str(colliding), "--allow-invalid", "-o", str(out)])
    assert result.exit_code == 0 and out.read_text().startswith("<mujoco")


def test_highlighted_links_are_coloured_red_and_no_others(colliding: Path) -> None:
    from rgdsl.derive.designfile import load_design
    from rgdsl.mjcf import compile_model
    from rgdsl.mjcf.names import geom_name
    from rgdsl.mjcf.render import HIGHLIGHT_RGBA, highlight_links
    from rgdsl.robot.build import build_robot

    robot = build_robot(load_design(colliding).graph)
    model = compile_model(robot, validate=False)
    before = model.geom_rgba.copy()
    highlight_links(model, [3, 6])
    ids = [model.geom(geom_name(i)).id for i in (3, 6)]
    assert np.allclose(model.geom_rgba[ids], HIGHLIGHT_RGBA)
    others = [g for g in range(model.ngeom) if g not in ids]
    assert np.array_equal(model.geom_rgba[others], before[others])


@pytest.fixture(scope="module")
def gl() -> str:
    from rgdsl.mjcf.render import GL_BACKENDS, _probe

    for backend in GL_BACKENDS:
        if _probe(backend):
            return backend
    pytest.skip("no offscreen OpenGL backend (install libegl1 libgl1-mesa-dri or libosmesa6)")


def _red_pixels(design: Path, tmp_path: Path, gl: str, *flags: str) -> tuple[int, str]:
    import imageio.v3 as iio

    out = tmp_path / f"{design.stem}.png"
    command = [sys.executable, "-m", "rgdsl.cli.main", "render", str(design), "-o", str(out)]
    env = {**os.environ, "MUJOCO_GL": gl}  # a fresh process: MuJoCo reads it once, at import
    args = [*command, "--width", "160", "--height", "120", *flags]
    done = subprocess.run(args, env=env, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr
    image = iio.imread(out).astype(int)
    red = (image[..., 0] > 150) & (image[..., 1] < 70) & (image[..., 2] < 70)
    return int(red.sum()), done.stderr


def test_render_allow_invalid_shows_the_colliding_links_in_red(
    gl: str, colliding: Path, frozen_lake_design: Path, tmp_path: Path
) -> None:
    red, note = _red_pixels(colliding, tmp_path, gl, "--allow-invalid")
    assert red > 20
    assert "shown in red" in note and FIRST_PAIR in note
    assert _red_pixels(frozen_lake_design, tmp_path, gl)[0] == 0
