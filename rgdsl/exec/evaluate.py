"""Evaluate one design: robot → MJCF → controller → :class:`EvalResult`.

This is the only place that wires the stages together for a single design: it builds the
robot of a design graph, rejects designs that collide with themselves at the start pose
(invalid, never simulated, as the original's ``presimulate``), compiles the model on the
terrain, and runs the controller from the model's start state. The result records every
constant used so it can be reproduced, and serialises to JSON (``rgc eval -o``) in a form
``rgc render --controls`` replays: ``controls`` (T × nu) and ``control_interval``.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rgdsl.control.config import MPPIConfig, apply_overrides
from rgdsl.control.early_stop import StopRule
from rgdsl.control.profiles import get_profile
from rgdsl.control.protocol import ControlResult, ProgressFn, get_controller
from rgdsl.diag import DeriveError, DesignFileError, MjcfCompileError, RgError
from rgdsl.exec.mujoco_log import silence_mujoco_warnings
from rgdsl.robot.load import complete_design, load_robot

if TYPE_CHECKING:
    import mujoco
    import networkx as nx

    from rgdsl.robot.model import Robot

__all__ = [
    "RESULT_FORMAT",
    "EvalResult",
    "build_model",
    "evaluate",
    "load_result",
    "resolve_config",
]

#: identifies an rgdsl evaluation-result JSON file (bump the version on incompatible change)
RESULT_FORMAT = "rgdsl-eval-result"
RESULT_VERSION = 1


@dataclass
class EvalResult:
    """The outcome of evaluating one design.

    Attributes
    ----------
    reward : float or None
        Mean per-step reward of the main episode; None when invalid.
    valid : bool
    reason : str
        Why the result is invalid (self-collision, divergence, above the bound); else "".
    terrain, profile, controller : str
        What it was evaluated with.
    seed : int
    config : dict
        Every controller constant (``MPPIConfig.to_dict()``), thread count included.
    sim_steps : int
    wall_time : float
        Seconds for the whole evaluation (model build included).
    controls : ndarray, shape (T, nu)
        The applied inputs, one row per control step.
    control_interval : int
        Sim steps each row of ``controls`` is held for.
    timestep : float
    timings : dict of str to float
        Seconds per phase (``build``, and the controller's own phases).
    design : str or None
        A label for the design (e.g. the file it came from).
    diverged_samples : int
        MPPI rollouts that diverged and were given weight 0.
    actuator : dict
        The actuator model the robot was built with (``ActuatorConfig.to_dict()``); results
        of different actuator models are different measurements.
    contact : dict
        The contact model it was simulated with (``ContactConfig.identity()``; empty in
        results made before it was recorded, which used the default).
    stopped_at : int or None
        The control step after which an early-stop rule ended the episode (``reward`` is then
        the mean over those steps only, a screening score); None for a whole episode.
    """

    reward: float | None
    valid: bool
    reason: str = ""
    terrain: str = ""
    profile: str = ""
    controller: str = "mppi"
    seed: int = 0
    config: dict[str, Any] = field(default_factory=dict)
    sim_steps: int = 0
    wall_time: float = 0.0
    controls: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    control_interval: int = 16
    timestep: float = 1.0 / 240.0
    timings: dict[str, float] = field(default_factory=dict)
    design: str | None = None
    diverged_samples: int = 0
    actuator: dict[str, Any] = field(default_factory=dict)
    stopped_at: int | None = None
    contact: dict[str, Any] = field(default_factory=dict)

    @property
    def steps_per_second(self) -> float:
        """Sim steps per wall-clock second of the whole evaluation."""
        return self.sim_steps / self.wall_time if self.wall_time > 0 else 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (``controls`` as nested lists)."""
        out = {"format": RESULT_FORMAT, "version": RESULT_VERSION}
        for f in dataclasses.fields(self):
            out[f.name] = getattr(self, f.name)
        out["controls"] = np.asarray(self.controls, float).tolist()
        out["steps_per_second"] = self.steps_per_second
        return out

    def to_json(self, *, indent: int | None = 2) -> str:
        """The result as JSON text (see :meth:`from_json`)."""
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, source: str = "<dict>") -> EvalResult:
        """Inverse of :meth:`to_dict`; a foreign or newer file is a DesignFileError."""
        if data.get("format") != RESULT_FORMAT:
            raise DesignFileError(
                f"{source}: not an rgdsl evaluation result (format {data.get('format')!r}, "
                f"expected {RESULT_FORMAT!r}); write one with `rgc eval -o FILE`."
            )
        if data.get("version") != RESULT_VERSION:
            raise DesignFileError(
                f"{source}: evaluation result version {data.get('version')!r} is not supported "
                f"(this rgdsl reads version {RESULT_VERSION})."
            )
        names = {f.name for f in dataclasses.fields(cls)}
        kwargs = {k: v for k, v in data.items() if k in names}
        for key in ("reward", "valid"):
            if key not in kwargs:
                raise DesignFileError(
                    f"{source}: the result has no {key!r} field; write it again with "
                    f"`rgc eval -o FILE`."
                )
        _check_result_types(kwargs, source)
        try:
            controls = np.asarray(kwargs.get("controls", []), float)
        except (TypeError, ValueError):
            raise DesignFileError(
                f"{source}: 'controls' must be a list of rows of numbers (T x nu), every row "
                f"as long as the others."
            ) from None
        kwargs["controls"] = controls.reshape(len(controls), -1) if controls.size else controls
        return cls(**kwargs)

    @classmethod
    def from_json(cls, text: str, *, source: str = "<string>") -> EvalResult:
        """Parse :meth:`to_json` output."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as err:
            raise DesignFileError(
                f"{source}: not JSON (line {err.lineno}, column {err.colno}: {err.msg}); "
                f"evaluation results are written by `rgc eval -o FILE`."
            ) from None
        except RecursionError:
            raise DesignFileError(f"{source}: the JSON is nested too deeply.") from None
        if not isinstance(data, dict):
            raise DesignFileError(f"{source}: expected a JSON object")
        return cls.from_dict(data, source=source)


_NUMBER = (int, float)
#: JSON types of the result fields a reader relies on, and how to say them
_RESULT_TYPES: dict[str, tuple[tuple[type, ...], str]] = {
    "reward": ((*_NUMBER, type(None)), "a number or null"),
    "valid": ((bool,), "true or false"),
    "reason": ((str,), "text"),
    "terrain": ((str,), "text"),
    "profile": ((str,), "text"),
    "controller": ((str,), "text"),
    "seed": ((int,), "an integer"),
    "config": ((dict,), "an object"),
    "sim_steps": ((int,), "an integer"),
    "wall_time": (_NUMBER, "a number"),
    "controls": ((list,), "a list of rows"),
    "control_interval": ((int,), "an integer"),
    "timestep": (_NUMBER, "a number"),
    "timings": ((dict,), "an object"),
    "design": ((str, type(None)), "text or null"),
    "diverged_samples": ((int,), "an integer"),
    "actuator": ((dict,), "an object"),
    "stopped_at": ((int, type(None)), "an integer or null"),
    "contact": ((dict,), "an object"),
}


def _check_result_types(values: Mapping[str, Any], source: str) -> None:
    """A DesignFileError naming the first field of the wrong JSON type (bools are not numbers)."""
    for key, (kinds, said) in _RESULT_TYPES.items():
        if key not in values:
            continue
        value = values[key]
        if (isinstance(value, bool) and bool not in kinds) or not isinstance(value, kinds):
            raise DesignFileError(
                f"{source}: the result's {key!r} must be {said}, got {json.dumps(value)[:40]}; "
                f"write it again with `rgc eval -o FILE`."
            )
    if values.get("control_interval", 1) < 1:
        raise DesignFileError(f"{source}: the result's 'control_interval' must be at least 1.")


def load_result(path: str | Path) -> EvalResult:
    """Read an evaluation result written by ``rgc eval -o``."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise DesignFileError(f"{path}: cannot read the result file: {err.strerror}") from None
    except UnicodeDecodeError:
        raise DesignFileError(
            f"{path}: not a text file (invalid UTF-8); evaluation results are written by "
            f"`rgc eval -o FILE`."
        ) from None
    return EvalResult.from_json(text, source=str(path))


def _refusal(err: RgError) -> str:
    """The reason, in one sentence, that a complete design cannot be simulated."""
    if isinstance(err, MjcfCompileError) and isinstance(err.__cause__, ValueError):
        lines = [x.strip() for x in str(err.__cause__).splitlines() if x.strip()]
        detail = "; ".join(lines).removeprefix("Error: ").rstrip(".")
        return (
            f"MuJoCo refuses to build this design's model ({detail}), so it cannot be "
            f"simulated; change the attribute it names (in the grammar or the design file)."
        )
    return f"the design cannot be built into a simulable robot: {str(err).rstrip('.')}."


def _terrain_of(terrain: Any) -> tuple[Any, str]:
    """A terrain object and its name, from a name, a path or a terrain object."""
    if not isinstance(terrain, str | Path):
        return terrain, str(getattr(terrain, "name", terrain))
    from rgdsl.terrain import load_terrain

    loaded = load_terrain(terrain)
    return loaded, str(getattr(loaded, "name", terrain))


def _horizon_hint(terrain: Any) -> int | None:
    for attr in ("horizon", "horizon_hint", "mpc_horizon"):
        value = getattr(terrain, attr, None)
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    return None


def build_model(
    design: nx.MultiDiGraph | Robot,
    terrain: Any = "flat",
    *,
    actuator: Any = None,
    contact: Any = None,
) -> mujoco.MjModel:
    """The compiled model ``evaluate`` simulates (no self-collision check): for replays.

    ``actuator``: an ``ActuatorConfig``, a model name or a result's ``actuator`` dict;
    ``contact``: a ``ContactConfig``, a contact model name or a result's ``contact`` dict.
    """
    from rgdsl.mjcf.actuators import ActuatorConfig
    from rgdsl.mjcf.compile import compile_model
    from rgdsl.mjcf.contact import ContactConfig

    silence_mujoco_warnings()
    terrain_obj, _ = _terrain_of(terrain)
    config = ActuatorConfig.of(actuator or None)
    contacts = ContactConfig.of(contact or None)
    return compile_model(
        load_robot(design), terrain_obj, config=config, contact=contacts, validate=False
    )


def resolve_config(
    profile: str,
    overrides: Mapping[str, Any],
    *,
    terrain: Any = None,
    seed: int = 0,
    nthread: int | None = None,
) -> MPPIConfig:
    """The config ``evaluate`` uses: profile, then the terrain's horizon hint, then
    ``overrides``, seed and thread count. ``terrain`` may be a name, a path or a terrain."""
    if isinstance(terrain, str | Path):
        terrain, _ = _terrain_of(terrain)
    config = get_profile(profile, horizon_hint=_horizon_hint(terrain))
    config = apply_overrides(config, overrides)
    changes: dict[str, Any] = {"seed": int(seed)}
    if nthread is not None:
        changes["nthread"] = int(nthread)
    return apply_overrides(config, changes)


def evaluate(
    design: nx.MultiDiGraph | Robot,
    *,
    terrain: Any = "flat",
    profile: str = "paper",
    overrides: Mapping[str, Any] | None = None,
    seed: int = 0,
    nthread: int | None = None,
    progress: ProgressFn | None = None,
    controller: str = "mppi",
    label: str | None = None,
    actuator: Any = None,
    stop: StopRule | None = None,
    contact: Any = None,
) -> EvalResult:
    """Evaluate one complete design with the original's MPC procedure.

    Parameters
    ----------
    design : networkx.MultiDiGraph, Robot or Design
        A derived design graph (built into a robot here), a robot, or a loaded design file.
    terrain : str, Path or terrain object
        A shipped terrain name (``"flat"``), a terrain file, or a loaded terrain. Its horizon
        hint (32 on the wall) replaces the paper horizon.
    profile : str
        ``"paper"``, ``"quick"`` or ``"tiny"`` (see :mod:`rgdsl.control.profiles`).
    overrides : mapping, optional
        Config fields to change, typed or as text (``{"samples": "32"}``).
    seed : int
        Controller seed; with the same inputs the result is identical for any thread count.
    nthread : int, optional
        MuJoCo threads (default: every available CPU).
    progress : callable, optional
        ``progress(done, total)`` per control step.
    controller : str
        A name in the ``rgdsl.controllers`` entry-point group.
    label : str, optional
        Recorded as ``EvalResult.design``.
    actuator : ActuatorConfig, str or dict, optional
        The actuator model (default: the original's motor law, ``ActuatorConfig()``);
        recorded as ``EvalResult.actuator``.
    contact : ContactConfig, str or dict, optional
        The contact model (default: MuJoCo's, ``ContactConfig()``; :mod:`rgdsl.mjcf.contact`);
        recorded as ``EvalResult.contact``.
    stop : StopRule, optional
        End the episode early when its running reward falls below the rule's bar (a
        screening evaluation, :mod:`rgdsl.control.early_stop`); the controller must accept a
        ``stop`` argument (MPPI does). Without one the evaluation is the full episode.

    Returns
    -------
    EvalResult
        Invalid (with a reason) when the design cannot become a robot MuJoCo accepts (e.g. an
        empty joint range), self-collides, the simulation diverges or the reward exceeds the
        bound; those are results, not exceptions, so one such design never stops a search.

    Raises
    ------
    RgError
        When the evaluation cannot run at all (incomplete design, unknown terrain, profile or
        controller, bad override, a terrain MuJoCo refuses).
    """
    from rgdsl.control.rollout import initial_state
    from rgdsl.mjcf.actuators import ActuatorConfig
    from rgdsl.mjcf.compile import check_design, compile_model
    from rgdsl.mjcf.contact import ContactConfig
    from rgdsl.robot import build_robot
    from rgdsl.robot.model import Robot

    silence_mujoco_warnings()
    start = time.perf_counter()
    ctrl = get_controller(controller)
    terrain_obj, terrain_name = _terrain_of(terrain)
    config = resolve_config(
        profile, overrides or {}, terrain=terrain_obj, seed=seed, nthread=nthread
    )
    config = dataclasses.replace(config, nthread=config.resolved_nthread())
    actuators = ActuatorConfig.of(actuator)
    contacts = ContactConfig.of(contact or None)
    common = {
        "terrain": terrain_name,
        "profile": profile,
        "controller": controller,
        "seed": int(seed),
        "config": config.to_dict(),
        "control_interval": config.interval,
        "timestep": config.dt,
        "design": label,
        "actuator": actuators.to_dict(),
        "contact": contacts.identity(),
    }
    design = complete_design(design)  # a partial design is the caller's mistake: an error
    try:  # the robot alone: whatever fails here is this design's own doing
        robot = design if isinstance(design, Robot) else build_robot(design)
        graph = None if design is robot else design  # names links by rule and type
        invalid = check_design(robot, config=actuators, graph=graph)
        reason = invalid.reason if invalid is not None else ""
    except (DeriveError, MjcfCompileError) as err:
        reason = _refusal(err)
    if reason:
        wall = time.perf_counter() - start
        return EvalResult(reward=None, valid=False, reason=reason, wall_time=wall, **common)
    # whatever fails here fails for the terrain's sake
    model = compile_model(robot, terrain_obj, config=actuators, contact=contacts, validate=False)
    build = time.perf_counter() - start
    early = {} if stop is None else {"stop": stop}  # a plug-in controller may not take it
    outcome: ControlResult = ctrl.optimise(
        model, initial_state(model), config=config, seed=int(seed), progress=progress, **early
    )
    wall = time.perf_counter() - start
    return EvalResult(
        reward=float(outcome.mean_reward) if outcome.valid else None,
        valid=outcome.valid,
        reason=outcome.reason,
        sim_steps=outcome.sim_steps,
        wall_time=wall,
        controls=outcome.controls,
        timings={"build": build, **outcome.timings},
        diverged_samples=outcome.diverged_samples,
        stopped_at=getattr(outcome, "stopped_at", None),
        **{**common, "control_interval": outcome.control_interval},
    )
