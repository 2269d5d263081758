"""``rgc render``: an offscreen image (and optionally a video) of a design on a terrain.

Picks an offscreen OpenGL backend first (``MUJOCO_GL`` if set, else EGL, else OSMesa), since
MuJoCo reads it when first imported. Without ``--controls`` the joints hold zero targets;
with it, the evaluation result (``rgc eval -o result.json``, read by
:func:`rgdsl.exec.load_result`) is replayed: its ``controls`` (T × nu), each row held for its
``control_interval`` sim steps, on the actuator model and (unless ``--terrain`` says otherwise)
the terrain it was evaluated with, since other motors or ground would replay another gait.
``--timelapse`` composites several instants of that episode into one picture (Figure 9).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import click

from rgdsl.diag import ConfigError

if TYPE_CHECKING:
    from rgdsl.exec import EvalResult


def _replayed(path: Path) -> EvalResult:
    """The evaluation result in ``path`` (``rgc eval -o``), refused when it has no controls."""
    from rgdsl.exec import load_result

    result = load_result(path)
    if len(result.controls) == 0:
        why = f" (it is invalid: {result.reason})" if not result.valid and result.reason else ""
        raise ConfigError(
            f"--controls {path}: the result has no controls to replay{why}; pass the result of "
            f"a valid evaluation (`rgc eval DESIGN -o FILE`)."
        )
    return result


#: The longest episode a time-lapse replays (10 minutes at 240 Hz: 144,000 steps, seconds of CPU).
MAX_TIMELAPSE_SECONDS = 600


def _check_timelapse_length(seconds: float) -> None:
    if seconds > MAX_TIMELAPSE_SECONDS:
        raise ConfigError(
            f"--seconds {seconds:g}: a time-lapse replays the whole episode before drawing it, "
            f"and more than {MAX_TIMELAPSE_SECONDS} s of simulation would take minutes; "
            f"shorten it (the controls of `rgc eval` last a few seconds)."
        )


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


@click.command("render")
@click.argument("design", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option(
    "--terrain",
    "terrain_name",
    default=None,
    help="Shipped terrain name or a terrain .toml path (default: the --controls result's "
    "terrain, else flat).",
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
    "--timelapse",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Also write a time-lapse picture (PNG): the robot at --frames instants of the "
    "episode, fading from early to late, from a fixed camera that frames its whole path.",
)
@click.option(
    "--frames",
    type=click.IntRange(1, 32),
    default=6,
    show_default=True,
    help="Instants shown in the --timelapse picture.",
)
@click.option(
    "--controls",
    "controls_path",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    default=None,
    help="An evaluation result (`rgc eval -o FILE`) whose controls are replayed, on the "
    "actuator and contact models it was evaluated with.",
)
@click.option(
    "--seconds",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    help="Episode length of the video and time-lapse (default: the controls' duration, or 4 s).",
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
    terrain_name: str | None,
    output: Path,
    video: Path | None,
    timelapse: Path | None,
    frames: int,
    controls_path: Path | None,
    seconds: float | None,
    width: int,
    height: int,
    fps: int,
    allow_invalid: bool,
) -> None:
    """Render DESIGN (a design .json) offscreen: a still, a video, a time-lapse."""
    from rgdsl.cli.paths import atomic_output, check_output

    from rgdsl.mjcf.render import select_gl_backend

    check_output(output, "-o")
    if video is not None:
        check_output(video, "--video", suffixes=(".gif", ".mp4"))
    if timelapse is not None:
        check_output(timelapse, "--timelapse", suffixes=(".png",))
        if seconds is not None:
            _check_timelapse_length(seconds)
    result = _replayed(controls_path) if controls_path is not None else None
    select_gl_backend()
    from rgdsl.exec.mujoco_log import silence_mujoco_warnings
    from rgdsl.mjcf.actuators import ActuatorConfig
    from rgdsl.mjcf.compile import compile_model
    from rgdsl.mjcf.contact import ContactConfig
    from rgdsl.mjcf.render import (
        TIMELAPSE_AZIMUTH,
        TIMELAPSE_ELEVATION,
        RenderConfig,
        highlight_links,
        render_rollout,
        render_still,
        render_timelapse,
        write_image,
        write_video,
    )
    from rgdsl.mjcf.replay import check_controls
    from rgdsl.terrain import load_terrain

    silence_mujoco_warnings()  # no MUJOCO_LOG.TXT in the working directory
    from rgdsl.mjcf.compile import check_design, describe_link
    from rgdsl.robot.load import robot_and_graph

    terrain_name = _terrain(terrain_name, result)
    actuator = ActuatorConfig.of((result.actuator if result is not None else None) or None)
    contact = ContactConfig.of((result.contact if result is not None else None) or None)
    robot, graph = robot_and_graph(design)
    invalid = check_design(robot, config=actuator, graph=graph)
    if invalid is not None and not allow_invalid:
        raise invalid
    model = compile_model(
        robot, load_terrain(terrain_name), config=actuator, contact=contact, validate=False
    )
    if invalid is not None:
        highlight_links(model, sorted({i for pair in invalid.pairs for i in pair}))
        shown = ", ".join(
            f"{describe_link(robot, a, graph)} with {describe_link(robot, b, graph)}"
            for a, b in invalid.pairs
        )
        click.echo(f"note: the design collides with itself, shown in red: {shown}", err=True)
    config = RenderConfig(width=width, height=height, fps=fps)
    controls, interval = None, 16
    if result is not None:  # every input checked before the first picture is written
        controls, interval = result.controls, result.control_interval
        try:
            check_controls(model, controls)
        except ConfigError:
            raise ConfigError(
                f"--controls {controls_path}: the result has {controls.shape[1]} control(s) per "
                f"step but {design} has {model.nu} joint(s); pass the result of evaluating "
                f"this design."
            ) from None
    if seconds is None:
        seconds = len(controls) * interval * model.opt.timestep if controls is not None else 4.0
    if video is not None:
        _check_video_size(seconds, fps, width, height)
    if timelapse is not None:
        _check_timelapse_length(seconds)
    with atomic_output(output, "-o") as temp:
        write_image(temp, render_still(model, config))
    click.echo(f"wrote {output}", err=True)
    if timelapse is not None:
        side = RenderConfig(
            width=width, height=height, azimuth=TIMELAPSE_AZIMUTH, elevation=TIMELAPSE_ELEVATION
        )
        picture = render_timelapse(
            model,
            controls=controls,
            control_interval=interval,
            seconds=seconds,
            frames=frames,
            config=side,
        )
        with atomic_output(timelapse, "--timelapse") as temp:
            write_image(temp, picture)
        click.echo(f"wrote {timelapse} ({frames} instants over {seconds:.2f} s)", err=True)
    if video is None:
        return
    clip = render_rollout(
        model, controls=controls, control_interval=interval, seconds=seconds, config=config
    )
    with atomic_output(video, "--video") as temp:
        write_video(temp, clip, fps)
    click.echo(f"wrote {video} ({len(clip)} frames)", err=True)


def _terrain(name: str | None, result: EvalResult | None) -> str:
    """``--terrain``, else the terrain the replayed result was evaluated on, else flat; a
    note when the controls are replayed on another terrain than they were optimised for."""
    if name is None:
        return (result.terrain if result is not None and result.terrain else None) or "flat"
    if result is not None and result.terrain and result.terrain != name:
        click.echo(
            f"note: the controls were optimised on {result.terrain!r} and are replayed on "
            f"{name!r}; the gait may not fit this terrain.",
            err=True,
        )
    return name
