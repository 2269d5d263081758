"""``rgc render``: an offscreen image (and optionally a video) of a design on a terrain.

Picks an offscreen OpenGL backend first (``MUJOCO_GL`` if set, else EGL, else OSMesa), since
MuJoCo reads it when first imported. Without ``--controls`` the joints hold zero targets;
with it, ``controls`` (T × nu) from the JSON file (e.g. ``rgc eval -o result.json``) are
replayed, each row held for ``control_interval`` sim steps (from the file, default 16).
"""

from __future__ import annotations

import json
from pathlib import Path

import click


def _controls(path: Path) -> tuple[list, int]:
    from rgdsl.diag import ConfigError

    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ConfigError(f"{path}: cannot read the controls JSON: {err}") from err
    if not isinstance(data, dict) or not isinstance(data.get("controls"), list):
        raise ConfigError(
            f"{path}: expected a JSON object with a 'controls' list (T x nu), as `rgc eval` writes"
        )
    interval = data.get("control_interval", 16)
    if not isinstance(interval, int) or interval < 1:
        raise ConfigError(
            f"{path}: 'control_interval' must be a positive integer, got {interval!r}"
        )
    return data["controls"], interval


@click.command("render")
@click.argument("design", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option(
    "--terrain",
    "terrain_name",
    default="flat",
    show_default=True,
    help="Shipped terrain name or a terrain .toml path.",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=Path("robot.png"),
    show_default=True,
    help="Still image of the start pose (PNG).",
)
@click.option(
    "--video",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Also write a video (.mp4 or .gif).",
)
@click.option(
    "--controls",
    "controls_path",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    default=None,
    help="JSON with 'controls' (T x nu) and 'control_interval'.",
)
@click.option(
    "--seconds",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    help="Video length (default: the controls' duration, or 4 s).",
)
@click.option("--width", type=click.IntRange(min=16), default=640, show_default=True)
@click.option("--height", type=click.IntRange(min=16), default=480, show_default=True)
@click.option("--fps", type=click.IntRange(min=1), default=30, show_default=True)
def render(
    design: Path,
    terrain_name: str,
    output: Path,
    video: Path | None,
    controls_path: Path | None,
    seconds: float | None,
    width: int,
    height: int,
    fps: int,
) -> None:
    """Render DESIGN (a design .json) offscreen to an image and optionally a video."""
    from rgdsl.cli.paths import atomic_output, check_output

    from rgdsl.mjcf.render import select_gl_backend

    check_output(output, "-o")
    if video is not None:
        check_output(video, "--video", suffixes=(".gif", ".mp4"))
    select_gl_backend()
    import numpy as np

    from rgdsl.envs import load_robot
    from rgdsl.exec.mujoco_log import silence_mujoco_warnings
    from rgdsl.mjcf.compile import compile_model
    from rgdsl.mjcf.render import (
        RenderConfig,
        render_rollout,
        render_still,
        write_image,
        write_video,
    )
    from rgdsl.terrain import load_terrain

    silence_mujoco_warnings()  # no MUJOCO_LOG.TXT in the working directory
    robot = load_robot(design)
    model = compile_model(robot, load_terrain(terrain_name))
    config = RenderConfig(width=width, height=height, fps=fps)
    with atomic_output(output, "-o") as temp:
        write_image(temp, render_still(model, config))
    click.echo(f"wrote {output}", err=True)
    if video is None:
        return
    controls, interval = None, 16
    if controls_path is not None:
        rows, interval = _controls(controls_path)
        controls = np.asarray(rows, dtype=float)
    if seconds is None:
        seconds = len(controls) * interval * model.opt.timestep if controls is not None else 4.0
    frames = render_rollout(
        model, controls=controls, control_interval=interval, seconds=seconds, config=config
    )
    with atomic_output(video, "--video") as temp:
        write_video(temp, frames, fps)
    click.echo(f"wrote {video} ({len(frames)} frames)", err=True)
