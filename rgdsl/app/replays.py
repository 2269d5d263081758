"""What an evaluation's recorded controls show when replayed: its forward speed and a video.

An :class:`~rgdsl.exec.EvalResult` keeps the controls it applied and the actuator model it
applied them with, so a replay from the start pose on the same terrain is the evaluated
episode again (the simulation is deterministic). ``rgc eval`` prints the speed beside the
reward, because a reward alone does not say whether a robot walks.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rgdsl.diag import ConfigError

__all__ = ["REWARD_SCALE", "forward_speed_of", "write_video_of"]

#: How to read a reward in words (4 + 2v for v m/s forward, roughly).
REWARD_SCALE = "reward 4.00 = standing still, 6.00 = walking at 1 m/s"


def forward_speed_of(design: Any, terrain: Any, result: Any) -> float:
    """The root's mean forward (+x) velocity, m/s, over a replay of ``result``'s episode."""
    from rgdsl.exec.evaluate import build_model
    from rgdsl.exec.speed import forward_speed

    model = build_model(design, terrain, actuator=result.actuator, contact=result.contact)
    return forward_speed(model, result.controls, result.control_interval)


def write_video_of(design: Any, terrain: Any, result: Any, path: Path) -> None:
    """Replay ``result``'s controls from the start pose and write them as a video at ``path``
    (``.gif``, or ``.mp4`` with imageio-ffmpeg). ConfigError when nothing was simulated."""
    from rgdsl.exec.evaluate import build_model
    from rgdsl.mjcf.render import RenderConfig, render_rollout, write_video

    if not len(result.controls):
        raise ConfigError(f"no video: the design was not simulated ({result.reason}).")
    model = build_model(design, terrain, actuator=result.actuator, contact=result.contact)
    config = RenderConfig()
    seconds = len(result.controls) * result.control_interval * result.timestep
    frames = render_rollout(
        model,
        controls=result.controls,
        control_interval=result.control_interval,
        seconds=seconds,
        config=config,
    )
    write_video(path, frames, config.fps)
