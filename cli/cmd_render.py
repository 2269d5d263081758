"""``rgc render``: an offscreen image (and optionally a video) of a design on a terrain.

Picks an offscreen OpenGL backend first (``MUJOCO_GL`` if set, else EGL, else OSMesa), since
MuJoCo reads it when first imported. Without ``--controls`` the joints hold zero targets;
with it, ``controls`` (T × nu) from the JSON file (e.g. ``rgc eval -o result.json``) are
replayed, each row held for ``control_interval`` sim steps (from the file, default 16).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import click

from rgdsl.diag import ConfigError

if TYPE_CHECKING:
    import numpy as np


def _controls(path: Path) -> tuple[list, int]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise ConfigError(f"--controls {path}: cannot read the file ({err.strerror}).") from None
    except UnicodeDecodeError:
        raise ConfigError(
            f"--controls {path}: not a text file (invalid UTF-8); pass the JSON written by "
            f"`rgc eval -o FILE`."
        ) from None
    except json.JSONDecodeError as err:
        raise ConfigError(
            f"--controls {path}: not JSON (line {err.lineno}, column {err.colno}: {err.msg}); "
            f"pass the file written by `rgc eval -o FILE`."
        ) from None
    except RecursionError:
        raise ConfigError(f"--controls {path}: the JSON is nested too deeply.") from None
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


#: The most memory the frames of one video may take (they are all held before writing).
MAX_VIDEO_BYTES = 2 * 1024**3


def _check_video_size(seconds: float, fps: int, width: int, height: int) -> None:
    frames = int(seconds * fps) + 1
    size = frames * width * height * 3
    if size > MAX_VIDEO_BYTES:
        raise ConfigError(
            f"--video: {frames:,} frames of {width}x{height} would take "
            f"{size / 1024**3:.1f} GiB of memory, over the {MAX_VIDEO_BYTES // 1024**3} GiB "
            f"limit; shorten it (--seconds) or lower --fps, --width or --height."
        )


def _control_array(rows: list, path: Path) -> np.ndarray:
    import numpy as np

    try:
        return np.asarray(rows, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(
            f"--controls {path}: 'controls' must be a list of rows of numbers (T x nu), "
            f"every row as long as the others."
        ) from None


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
@click.option("--width", type=click.IntRange(16, 8192), default=640, show_default=True)
@click.option("--height", type=click.IntRange(16, 8192), default=480, show_default=True)
@click.option("--fps", type=click.IntRange(1, 240), default=30, show_default=True)
@click.option(
    "--allow-invalid",
    is_flag=True,
    help="Render even if the design self-collides, with the colliding links in red.",
)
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
    allow_invalid: bool,
) -> None:
    """Render DESIGN (a design .json) offscreen to an image and optionally a video."""
    from rgdsl.cli.paths import atomic_output, check_output

    from rgdsl.mjcf.render import select_gl_backend

    check_output(output, "-o")
    if video is not None:
        check_output(video, "--video", suffixes=(".gif", ".mp4"))
    select_gl_backend()
    from rgdsl.exec.mujoco_log import silence_mujoco_warnings
    from rgdsl.mjcf.compile import compile_model
    from rgdsl.mjcf.render import (
        RenderConfig,
        highlight_links,
        render_rollout,
        render_still,
        write_image,
        write_video,
    )
    from rgdsl.terrain import load_terrain

    silence_mujoco_warnings()  # no MUJOCO_LOG.TXT in the working directory
    from rgdsl.derive.designfile import load_design
    from rgdsl.mjcf.compile import check_design, describe_link
    from rgdsl.robot.build import build_robot

    graph = load_design(design, require_complete=True).graph
    robot = build_robot(graph)
    invalid = check_design(robot, graph=graph)
    if invalid is not None and not allow_invalid:
        raise invalid
    model = compile_model(robot, load_terrain(terrain_name), validate=False)
    if invalid is not None:
        highlight_links(model, sorted({i for pair in invalid.pairs for i in pair}))
        shown = ", ".join(
            f"{describe_link(robot, a, graph)} with {describe_link(robot, b, graph)}"
            for a, b in invalid.pairs
        )
        click.echo(f"note: the design collides with itself, shown in red: {shown}", err=True)
    config = RenderConfig(width=width, height=height, fps=fps)
    controls, interval = None, 16
    if video is not None:  # every input checked before the first picture is written
        if controls_path is not None:
            rows, interval = _controls(controls_path)
            controls = _control_array(rows, controls_path)
        if seconds is None:
            seconds = len(controls) * interval * model.opt.timestep if controls is not None else 4.0
        _check_video_size(seconds, fps, width, height)
    with atomic_output(output, "-o") as temp:
        write_image(temp, render_still(model, config))
    click.echo(f"wrote {output}", err=True)
    if video is None or seconds is None:
        return
    frames = render_rollout(
        model, controls=controls, control_interval=interval, seconds=seconds, config=config
    )
    with atomic_output(video, "--video") as temp:
        write_video(temp, frames, fps)
    click.echo(f"wrote {video} ({len(frames)} frames)", err=True)
