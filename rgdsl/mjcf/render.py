"""Offscreen rendering of emitted models: still images and videos of a control sequence.

MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` when ``mujoco`` is first imported, so the
backend must be chosen before that. :func:`select_gl_backend` does it for a process that has
not imported mujoco yet: it keeps a ``MUJOCO_GL`` the user set, and otherwise probes ``egl``
then ``osmesa`` in a subprocess and sets the first that renders. On Debian the packages are
``libegl1`` + ``libgl1-mesa-dri`` (EGL, Mesa's software driver works without a GPU) or
``libosmesa6`` (OSMesa).

The camera tracks the root body (``link0``) from the front-left, so a walking robot stays in
frame.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rgdsl.diag import ConfigError, RgError

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "GL_BACKENDS",
    "RenderConfig",
    "RenderUnavailable",
    "highlight_links",
    "render_rollout",
    "render_still",
    "select_gl_backend",
    "write_image",
    "write_video",
]

GL_BACKENDS: tuple[str, ...] = ("egl", "osmesa")
_PROBE = (
    "import mujoco\n"
    'm = mujoco.MjModel.from_xml_string(\'<mujoco><worldbody><light pos="0 0 3"/>'
    '<geom type="sphere" size="0.5"/></worldbody></mujoco>\')\n'
    "r = mujoco.Renderer(m, 32, 32); d = mujoco.MjData(m); mujoco.mj_forward(m, d)\n"
    "r.update_scene(d); assert r.render().max() > 0\n"
)


class RenderUnavailable(RgError, RuntimeError):
    """No OpenGL backend can render offscreen on this machine."""


def _probe(backend: str) -> bool:
    env = {**os.environ, "MUJOCO_GL": backend, "PYOPENGL_PLATFORM": backend}
    try:
        result = subprocess.run(
            [sys.executable, "-c", _PROBE], env=env, capture_output=True, timeout=60
        )
    except (OSError, subprocess.TimeoutExpired):
        return False
    return result.returncode == 0


def select_gl_backend() -> str:
    """The offscreen GL backend to use, setting ``MUJOCO_GL`` (and PyOpenGL's platform) if unset.

    Raises :class:`RenderUnavailable` naming the packages to install when none works.
    """
    chosen = os.environ.get("MUJOCO_GL", "").strip().lower()
    if chosen:
        return chosen
    for backend in GL_BACKENDS:
        if _probe(backend):
            os.environ["MUJOCO_GL"] = backend
            os.environ.setdefault("PYOPENGL_PLATFORM", backend)
            return backend
    raise RenderUnavailable(
        "no offscreen OpenGL backend works here (tried MUJOCO_GL=egl and osmesa). Install "
        "EGL (Debian: apt-get install libegl1 libgl1-mesa-dri) or OSMesa (apt-get install "
        "libosmesa6), or set MUJOCO_GL yourself."
    )


#: Near clipping plane in metres. MuJoCo scales ``znear`` by the model's extent, which the
#: 80 m terrain floor makes ~80 m, so the near plane sat 0.8 m from the camera and cut the
#: ground in front of it away: a black band at the bottom of every render.
NEAR_CLIP_M = 0.01


class RenderConfig:
    """Image size and tracking-camera placement (metres and degrees).

    ``distance=None`` fits the camera to the robot (its whole start pose in frame plus a
    margin, at least 1.2 m), so a long design is not cut off at the edge. The elevation is steep
    enough (-35°) that the top edge of the frame still looks down at the ground: at -20° the
    view rose above the horizon into the empty (black) background.
    """

    def __init__(
        self,
        width: int = 640,
        height: int = 480,
        distance: float | None = None,
        azimuth: float = 60.0,
        elevation: float = -35.0,
        fps: int = 30,
    ) -> None:
        if width < 1 or height < 1 or fps < 1:
            raise ConfigError(
                f"width, height and fps must be positive, got {width}x{height} @ {fps}"
            )
        self.width, self.height, self.fps = width, height, fps
        self.distance, self.azimuth, self.elevation = distance, azimuth, elevation


def _renderer(model: mujoco.MjModel, config: RenderConfig) -> mujoco.Renderer:
    import mujoco

    model.vis.global_.offwidth = max(model.vis.global_.offwidth, config.width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, config.height)
    model.vis.map.znear = NEAR_CLIP_M / max(float(model.stat.extent), 1e-6)
    try:
        return mujoco.Renderer(model, height=config.height, width=config.width)
    except Exception as err:  # mujoco raises several types for a missing GL context
        backend = os.environ.get("MUJOCO_GL", "<unset>")
        raise RenderUnavailable(
            f"cannot create an offscreen renderer (MUJOCO_GL={backend}): {err}. Set MUJOCO_GL=egl "
            f"or osmesa before importing mujoco, with libegl1 + libgl1-mesa-dri or libosmesa6 "
            f"installed."
        ) from err


#: Closest the fitted camera comes (the old fixed distance, right for a small robot).
MIN_DISTANCE_M = 1.2


def fitted_distance(model: mujoco.MjModel, data: mujoco.MjData, config: RenderConfig) -> float:
    """Camera distance at which every robot geom at its current pose fits the frame.

    The bounding sphere of the robot's geoms (world body excluded) around the root's subtree
    centre of mass, which the tracking camera looks at, must fit the narrower field of view,
    with a 15 % margin.
    """
    import mujoco

    root = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "link0")
    centre = data.subtree_com[root] if root >= 0 else np.zeros(3)
    robot = model.geom_bodyid > 0
    if not robot.any():
        return MIN_DISTANCE_M
    reach = np.linalg.norm(data.geom_xpos[robot] - centre, axis=1) + model.geom_rbound[robot]
    half_fovy = np.radians(model.vis.global_.fovy) / 2.0
    half_fov = min(half_fovy, np.arctan(np.tan(half_fovy) * config.width / config.height))
    return max(MIN_DISTANCE_M, 1.15 * float(reach.max()) / float(np.sin(half_fov)))


#: Colour of the links a render highlights (the self-colliding ones): a red no default has.
HIGHLIGHT_RGBA = (0.9, 0.1, 0.1, 1.0)


def highlight_links(model: mujoco.MjModel, links: Sequence[int]) -> None:
    """Colour the geoms of robot ``links`` (link indices) red in ``model``, in place."""
    import mujoco

    from rgdsl.mjcf import names

    for index in links:
        geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, names.geom_name(index))
        if geom >= 0:
            model.geom_rgba[geom] = HIGHLIGHT_RGBA


def _camera(model: mujoco.MjModel, config: RenderConfig, data: mujoco.MjData) -> mujoco.MjvCamera:
    import mujoco

    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "link0")
    camera.distance = (
        config.distance if config.distance is not None else fitted_distance(model, data, config)
    )
    camera.azimuth = config.azimuth
    camera.elevation = config.elevation
    return camera


def render_still(model: mujoco.MjModel, config: RenderConfig | None = None) -> np.ndarray:
    """An (H, W, 3) uint8 image of the model at its start pose."""
    import mujoco

    config = config or RenderConfig()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    with _renderer(model, config) as renderer:
        renderer.update_scene(data, camera=_camera(model, config, data))
        return renderer.render().copy()


def render_rollout(
    model: mujoco.MjModel,
    *,
    controls: np.ndarray | None = None,
    control_interval: int = 16,
    seconds: float = 4.0,
    config: RenderConfig | None = None,
) -> list[np.ndarray]:
    """Frames of a simulation from the start pose, at ``config.fps``.

    ``controls`` is a (T, nu) array of joint targets, each held for ``control_interval`` sim
    steps (the last one is held after the sequence ends); ``None`` means zero targets.
    """
    import mujoco

    config = config or RenderConfig()
    if controls is not None:
        controls = np.asarray(controls, dtype=float)
        if controls.ndim != 2 or controls.shape[1] != model.nu or len(controls) == 0:
            raise ConfigError(f"controls must have shape (T, {model.nu}), got {controls.shape}")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    nstep = round(seconds / model.opt.timestep)
    every = max(1, round(1.0 / (config.fps * model.opt.timestep)))
    frames: list[np.ndarray] = []
    camera = _camera(model, config, data)  # fitted to the start pose, then fixed
    with _renderer(model, config) as renderer:
        for step in range(nstep + 1):
            if step % every == 0:
                renderer.update_scene(data, camera=camera)
                frames.append(renderer.render().copy())
            if controls is not None:
                data.ctrl[:] = controls[min(step // control_interval, len(controls) - 1)]
            mujoco.mj_step(model, data)
    return frames


def write_image(path: str | Path, frame: np.ndarray) -> None:
    """Write a PNG (or any format imageio knows by the suffix)."""
    import imageio.v3 as iio

    iio.imwrite(str(path), frame)


def write_video(path: str | Path, frames: Sequence[np.ndarray], fps: int) -> None:
    """Write ``.gif`` (pillow) or ``.mp4`` (imageio-ffmpeg) by the file suffix."""
    import imageio.v3 as iio

    suffix = Path(path).suffix.lower()
    if suffix == ".gif":
        iio.imwrite(str(path), np.stack(frames), duration=1000.0 / fps, loop=0)
    elif suffix == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError as err:
            raise ConfigError(
                "writing .mp4 needs imageio-ffmpeg (pip install imageio-ffmpeg); or use .gif"
            ) from err
        import imageio.v2 as iio2

        with iio2.get_writer(str(path), fps=fps, codec="libx264", macro_block_size=8) as writer:
            for frame in frames:
                writer.append_data(frame)
    else:
        raise ConfigError(f"unsupported video format {suffix!r}; use .mp4 or .gif")
