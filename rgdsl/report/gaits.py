"""Pictures of a store's designs: a still of each, and a time-lapse of its optimised gait.

A results store keeps each evaluation's reward, seed and evaluator identity but not the
controls MPPI found (T × nu floats per evaluation would dwarf the rest of the store). The
evaluation is deterministic in its inputs, so a time-lapse re-evaluates the design with the
store's own evaluator settings and the evaluation's seed, and the report shows the replayed
reward beside the stored one: equal means the gait pictured is the one the search scored; a
difference (an edited terrain file, another rgdsl) is stated, never hidden.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from rgdsl.diag import RgError

if TYPE_CHECKING:
    import numpy as np

    from rgdsl.store import EvaluationRecord

__all__ = ["Gait", "PictureSize", "ReplaySetting", "png_bytes", "record_gait", "render_design"]


@dataclass(frozen=True)
class PictureSize:
    """Pixel sizes of the report's pictures and the instants in a time-lapse."""

    still: tuple[int, int] = (320, 240)
    timelapse: tuple[int, int] = (640, 300)
    frames: int = 6


@dataclass(frozen=True)
class ReplaySetting:
    """How a store evaluated its designs on one terrain: what a re-evaluation needs."""

    terrain: str
    profile: str
    overrides: dict[str, Any] = field(default_factory=dict)
    actuator: dict[str, Any] = field(default_factory=dict)
    contact: dict[str, Any] = field(default_factory=dict)


def replay_settings(evaluators: Iterable[tuple[str, str, dict[str, Any]]]) -> list[ReplaySetting]:
    """The settings of each ``(terrain label, key, identity)`` a store evaluated with.

    An identity without a profile (a store imported from the original's CSV logs records no
    evaluator) has none: its designs cannot be replayed.
    """
    out = []
    for terrain, _key, identity in evaluators:
        if terrain and isinstance(identity, dict) and isinstance(identity.get("profile"), str):
            out.append(
                ReplaySetting(
                    terrain=terrain,
                    profile=identity["profile"],
                    overrides=dict(identity.get("overrides") or {}),
                    actuator=dict(identity.get("actuator") or {}),
                    contact=dict(identity.get("contact") or {}),
                )
            )
    return out


def png_bytes(image: np.ndarray) -> bytes:
    """An (H, W, 3) uint8 image as PNG file bytes."""
    import imageio.v3 as iio

    return bytes(iio.imwrite("<bytes>", image, extension=".png"))


def _model(graph: Any, setting: ReplaySetting) -> Any:
    from rgdsl.exec import build_model

    return build_model(
        graph, setting.terrain, actuator=setting.actuator or None, contact=setting.contact or None
    )


def render_design(graph: Any, setting: ReplaySetting, size: tuple[int, int]) -> bytes:
    """A still of the design's start pose on the setting's terrain, as PNG bytes."""
    from rgdsl.mjcf.render import RenderConfig, render_still

    model = _model(graph, setting)
    return png_bytes(render_still(model, RenderConfig(width=size[0], height=size[1])))


@dataclass(frozen=True)
class Gait:
    """A re-evaluated design's time-lapse and how its reward compares with the stored one."""

    terrain: str
    seed: int
    stored_reward: float | None
    replayed_reward: float | None
    timelapse: bytes | None
    note: str = ""

    @property
    def reproduced(self) -> bool:
        return (
            self.stored_reward is not None
            and self.replayed_reward is not None
            and abs(self.stored_reward - self.replayed_reward)
            <= 1e-9 * max(1.0, abs(self.stored_reward))
        )


def record_gait(
    graph: Any,
    record: EvaluationRecord,
    setting: ReplaySetting,
    size: PictureSize,
    *,
    seed: int | None = None,
    stored_reward: float | None = None,
) -> Gait:
    """Re-evaluate ``record``'s design as the store did and draw the gait as a time-lapse.

    ``seed`` and ``stored_reward`` default to the record's own (a multi-terrain store passes
    the terrain's). An evaluation that fails or comes out invalid now is a :class:`Gait`
    without a picture whose note says why.
    """
    from rgdsl.exec import evaluate
    from rgdsl.mjcf.render import (
        TIMELAPSE_AZIMUTH,
        TIMELAPSE_ELEVATION,
        RenderConfig,
        render_timelapse,
    )

    seed = record.eval_seed if seed is None else seed
    stored = record.reward if stored_reward is None else stored_reward
    try:
        result = evaluate(
            graph,
            terrain=setting.terrain,
            profile=setting.profile,
            overrides=setting.overrides,
            seed=seed,
            actuator=setting.actuator or None,
            contact=setting.contact or None,
        )
    except RgError as err:
        return Gait(setting.terrain, seed, stored, None, None, f"could not re-evaluate: {err}")
    if not result.valid or len(result.controls) == 0:
        why = result.reason or "invalid"
        return Gait(setting.terrain, seed, stored, None, None, f"invalid when re-evaluated: {why}")
    model = _model(graph, setting)
    config = RenderConfig(
        width=size.timelapse[0],
        height=size.timelapse[1],
        azimuth=TIMELAPSE_AZIMUTH,
        elevation=TIMELAPSE_ELEVATION,
    )
    seconds = len(result.controls) * result.control_interval * float(model.opt.timestep)
    image = render_timelapse(
        model,
        controls=result.controls,
        control_interval=result.control_interval,
        seconds=seconds,
        frames=size.frames,
        config=config,
    )
    return Gait(setting.terrain, seed, stored, result.reward, png_bytes(image))
