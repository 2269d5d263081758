"""Offscreen rendering of emitted models: still images and videos of a control sequence.

MuJoCo picks its OpenGL backend from ``MUJOCO_GL`` when ``mujoco`` is first imported, so the
backend must be chosen before that. :func:`select_gl_backend` does it for a process that has
not imported mujoco yet: it keeps a ``MUJOCO_GL`` the user set, and otherwise probes ``egl``
then ``osmesa`` in a subprocess and sets the first that renders. On Debian the packages are
``libegl1`` + ``libgl1-mesa-dri`` (EGL, Mesa's software driver works without a GPU) or
``libosmesa6`` (OSMesa).

Videos track the root body (``link0``) from the front-left, so a walking robot stays in frame,
at a distance fitted to every pose of the episode. A time-lapse (:func:`render_timelapse`, the
paper's Figure 9) is one picture from a fixed camera that frames every link at every step of the
episode, with the robot drawn at several instants, fading from early to late.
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
from rgdsl.mjcf.replay import Episode, replay, robot_geoms

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "GL_BACKENDS",
    "RenderConfig",
    "RenderUnavailable",
    "highlight_links",
    "render_rollout",
    "render_still",
    "render_timelapse",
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

    ``distance=None`` fits the camera to the robot, at least 1.2 m away, so a long design is
    not cut off at the edge: a still frames its start pose, a video every pose of its episode
    and a time-lapse every link at every step of it (plus a margin each). The elevation is steep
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


def _half_fov(model: mujoco.MjModel, config: RenderConfig) -> float:
    """Half the narrower field of view (radians): the cone a tracked robot must stay in."""
    half_fovy = np.radians(model.vis.global_.fovy) / 2.0
    return float(min(half_fovy, np.arctan(np.tan(half_fovy) * config.width / config.height)))


def _reach_distance(model: mujoco.MjModel, reach: float, config: RenderConfig) -> float:
    return max(MIN_DISTANCE_M, 1.15 * reach / float(np.sin(_half_fov(model, config))))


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
    return _reach_distance(model, float(reach.max()), config)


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


def _camera(
    model: mujoco.MjModel,
    config: RenderConfig,
    data: mujoco.MjData,
    reach: float | None = None,
) -> mujoco.MjvCamera:
    """The tracking camera; ``reach`` (an episode's, see :class:`Episode`) sets its distance
    for a whole episode, else the pose in ``data`` does."""
    import mujoco

    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "link0")
    if config.distance is not None:
        camera.distance = config.distance
    elif reach is not None:
        camera.distance = _reach_distance(model, reach, config)
    else:
        camera.distance = fitted_distance(model, data, config)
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


def frame_steps(model: mujoco.MjModel, seconds: float, fps: int) -> list[int]:
    """The sim steps a video of ``seconds`` at ``fps`` shows (the start and every 1/fps)."""
    nstep = round(seconds / model.opt.timestep)
    every = max(1, round(1.0 / (fps * model.opt.timestep)))
    return list(range(0, nstep + 1, every))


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
    steps (the last one is held after the sequence ends); ``None`` means zero targets. The
    tracking camera's distance fits the robot's largest extent over the whole episode.
    """
    import mujoco

    config = config or RenderConfig()
    episode = replay(
        model,
        frame_steps(model, seconds, config.fps),
        controls=controls,
        control_interval=control_interval,
    )
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    camera = _camera(model, config, data, reach=episode.reach)
    frames: list[np.ndarray] = []
    with _renderer(model, config) as renderer:
        for state in episode.states:
            _set_state(model, data, state)
            renderer.update_scene(data, camera=camera)
            frames.append(renderer.render().copy())
    return frames


def _set_state(model: mujoco.MjModel, data: mujoco.MjData, state: np.ndarray) -> None:
    import mujoco

    mujoco.mj_setState(model, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    mujoco.mj_forward(model, data)


#: A time-lapse's default view: from the robot's right side (+x, forward, runs left to right
#: in the picture), looking down enough that the frame shows ground, not sky, at the top.
TIMELAPSE_AZIMUTH = 90.0
TIMELAPSE_ELEVATION = -30.0
#: Opacity of the earliest robot in a time-lapse; the last is opaque.
TIMELAPSE_FIRST_ALPHA = 0.25
#: The geom group a time-lapse moves the robot to while it renders the empty terrain.
_HIDDEN_GROUP = 5


def fade_alphas(count: int, first: float = TIMELAPSE_FIRST_ALPHA) -> np.ndarray:
    """Opacity of each of ``count`` instants, rising linearly from ``first`` to 1."""
    if count == 1:
        return np.ones(1)
    return first + (1.0 - first) * np.arange(count) / (count - 1)


def composite(
    background: np.ndarray, layers: Sequence[tuple[np.ndarray, np.ndarray]]
) -> np.ndarray:
    """``background`` with each ``(image, mask)`` layer's masked pixels blended over it in order.

    The opacities come from :func:`fade_alphas`, so later layers sit on top and are stronger.
    """
    out = np.asarray(background, dtype=float).copy()
    for alpha, (image, mask) in zip(fade_alphas(len(layers)), layers, strict=True):
        out[mask] = (1.0 - alpha) * out[mask] + alpha * np.asarray(image, dtype=float)[mask]
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def timelapse_camera(
    model: mujoco.MjModel, episode: Episode, config: RenderConfig
) -> mujoco.MjvCamera:
    """A fixed camera at ``config``'s angles that sees the box every link stayed in."""
    import mujoco

    from rgdsl.mjcf.framing import fit_distance

    lookat = (episode.low + episode.high) / 2.0
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    points = episode.low + corners * (episode.high - episode.low)
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = lookat
    camera.azimuth = config.azimuth
    camera.elevation = config.elevation
    camera.distance = config.distance or max(
        MIN_DISTANCE_M,  # a robot that stays put is drawn at the scale of a still
        fit_distance(
            points,
            np.zeros(len(points)),
            lookat,
            azimuth=config.azimuth,
            elevation=config.elevation,
            fovy=float(model.vis.global_.fovy),
            aspect=config.width / config.height,
        ),
    )
    return camera


def render_timelapse(
    model: mujoco.MjModel,
    *,
    controls: np.ndarray | None = None,
    control_interval: int = 16,
    seconds: float = 4.0,
    frames: int = 6,
    config: RenderConfig | None = None,
) -> np.ndarray:
    """One (H, W, 3) picture of an episode: the robot at ``frames`` evenly spaced instants
    from the start to ``seconds``, each blended over the empty terrain, early ones faint.

    The robot's pixels come from MuJoCo's segmentation render, so the blend is exact at every
    edge, and the terrain behind a faint robot is the terrain itself (rendered once with the
    robot hidden), not a darker copy of it. ``config`` defaults to a side view
    (:data:`TIMELAPSE_AZIMUTH`, :data:`TIMELAPSE_ELEVATION`).
    """
    import mujoco

    if frames < 1:
        raise ConfigError(f"a time-lapse needs at least one frame, got {frames}")
    config = config or RenderConfig(azimuth=TIMELAPSE_AZIMUTH, elevation=TIMELAPSE_ELEVATION)
    nstep = round(seconds / model.opt.timestep)
    steps = sorted({round(x) for x in np.linspace(0, nstep, frames)})
    episode = replay(model, steps, controls=controls, control_interval=control_interval)
    camera = timelapse_camera(model, episode, config)
    data = mujoco.MjData(model)
    robot = np.zeros(model.ngeom, dtype=bool)
    robot[robot_geoms(model)] = True
    hidden = mujoco.MjvOption()
    hidden.geomgroup[_HIDDEN_GROUP] = 0
    groups = model.geom_group.copy()
    layers = []
    with _renderer(model, config) as renderer:
        _set_state(model, data, episode.states[0])
        try:
            model.geom_group[robot] = _HIDDEN_GROUP
            renderer.update_scene(data, camera=camera, scene_option=hidden)
            background = renderer.render().copy()
        finally:
            model.geom_group[:] = groups
        for state in episode.states:
            _set_state(model, data, state)
            renderer.update_scene(data, camera=camera)
            image = renderer.render().copy()
            renderer.enable_segmentation_rendering()
            renderer.update_scene(data, camera=camera)
            ids = renderer.render()
            renderer.disable_segmentation_rendering()
            is_geom = ids[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)
            mask = is_geom & robot[np.clip(ids[..., 0], 0, model.ngeom - 1)]
            layers.append((image, mask))
    return composite(background, layers)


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
