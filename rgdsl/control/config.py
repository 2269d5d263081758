"""MPPI configuration: every constant of RoboGrammar's controller in one frozen dataclass.

The defaults are the original's (``docs/compatibility.md`` §4.1, paper Table 2): dt 1/240 s,
16 sim steps per control input, an episode of 128 control steps, horizon 16 (32 on the wall
terrain), 512 samples for the warm-up update and 64 afterwards, κ = 1, discount 0.99 per
control step, history σ 0.05, warm-start σ 0.25, the 5-tap FIR noise filter and a result bound
of 10. Overrides come from Python (:func:`dataclasses.replace`) or from text
(:func:`apply_overrides`, used by ``rgc eval --set k=v``); both are validated.
"""

from __future__ import annotations

import dataclasses
import math
import os
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from rgdsl.diag import ConfigError
from rgdsl.settings import describe, parse_value

__all__ = [
    "FIR_TAPS",
    "REWARD_DIR",
    "REWARD_UP",
    "REWARD_VEL",
    "SIZE_LIMITS",
    "MPPIConfig",
    "apply_overrides",
    "default_nthread",
]

#: The original's reward weights (RoboGrammar's forward-locomotion reward) in MuJoCo's z-up
#: frame, the one place they are written: per sim step r = dir·R[:,0] + up·R[:,1] + vel·v,
#: with R the root body's rotation (columns: its local axes in world coordinates) and v the
#: root's world linear velocity. The original scores −2·(base x axis)ₓ + 2·(base y axis)ᵧ +
#: 2·vₓ in Bullet's y-up world; Bullet's world y is MuJoCo's world z, local axes keep their
#: meaning, so an upright robot heading +x standing still scores 4. MPPI's evaluation
#: (:mod:`rgdsl.control.reward`) and the dm_control environments (:mod:`rgdsl.envs.reward`)
#: both read these.
REWARD_DIR: tuple[float, float, float] = (-2.0, 0.0, 0.0)
REWARD_UP: tuple[float, float, float] = (0.0, 0.0, 2.0)
REWARD_VEL: tuple[float, float, float] = (2.0, 0.0, 0.0)

#: RoboGrammar's low-pass noise filter (pass < 2 Hz, stop > 4 Hz at 15 Hz control rate).
FIR_TAPS: tuple[float, ...] = (
    0.10422766377112629,
    0.3239870556899027,
    0.3658903830367387,
    0.3239870556899027,
    0.10422766377112629,
)


#: Upper bounds of the fields that size the controller's arrays, checked before anything is
#: allocated (``--set horizon=1000000000`` once asked for 74.5 GiB). Each is far above the
#: original's value; a terrain's ``[control] horizon`` has the same bound
#: (``rgdsl.terrain.format.MAX_HORIZON``).
SIZE_LIMITS: dict[str, int] = {
    "horizon": 1024,
    "interval": 1000,
    "episode": 100_000,
    "first_samples": 65_536,
    "samples": 65_536,
    "fir_taps": 64,
}
_ORIGINAL_SIZES = {
    "horizon": "16, 32 on the wall terrain",
    "interval": 16,
    "episode": 128,
    "first_samples": 512,
    "samples": 64,
    "fir_taps": "5 taps",
}


def default_nthread() -> int:
    """CPUs this process may run on (affinity-aware; oversubscription only slows MuJoCo)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - non-Linux
        return max(1, os.cpu_count() or 1)


@dataclass(frozen=True)
class MPPIConfig:
    """Every constant of one MPPI evaluation.

    Attributes
    ----------
    dt : float
        Sim time step in seconds. Not a knob: it must equal the model's ``opt.timestep``
        (checked when the controller starts) so a wrong model is caught, not silently used.
    interval : int
        Sim steps per control input (zero-order hold).
    episode : int
        Control steps in the main episode (T); the result averages T·interval sim rewards.
    horizon : int
        Planning horizon H in control steps. Must be even (the history period uses H/2).
    first_samples, samples : int
        Samples K of the warm-up update, and of every update in the episode loop.
    kappa : float
        Inverse temperature of the weights ``exp(κ (R − max R))``.
    discount : float
        γ, applied once per control step inside a rollout (γ^j for control step j).
    history_sigma, warm_sigma : float
        Noise σ of history (even k) and warm-start (odd k) samples, before filtering.
    fir_taps : tuple of float
        Noise filter; column j of the noise is Σ_i taps[i]·raw[:, j+i].
    result_bound : float
        A mean reward above this is an exploit of the simulator, reported invalid.
    reward_dir, reward_up, reward_vel : tuple of 3 floats
        Reward weights (MuJoCo world, z up) on the root's local x axis, its local y axis and
        its linear velocity: r = dir·R[:,0] + up·R[:,1] + vel·v.
    max_speed : float
        A root speed (m/s) above this in any state counts as a divergence.
    nthread : int or None
        MuJoCo rollout threads; None means every CPU this process may use. Results do not
        depend on it.
    seed : int
        Base seed: sample k of an update draws from ``seed + k`` and the seed then advances
        by K, as in the original.
    """

    dt: float = 1.0 / 240.0
    interval: int = 16
    episode: int = 128
    horizon: int = 16
    first_samples: int = 512
    samples: int = 64
    kappa: float = 1.0
    discount: float = 0.99
    history_sigma: float = 0.05
    warm_sigma: float = 0.25
    fir_taps: tuple[float, ...] = field(default=FIR_TAPS)
    result_bound: float = 10.0
    reward_dir: tuple[float, float, float] = REWARD_DIR
    reward_up: tuple[float, float, float] = REWARD_UP
    reward_vel: tuple[float, float, float] = REWARD_VEL
    max_speed: float = 100.0
    nthread: int | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        self._check_types()
        self._check_ranges()

    def _check_types(self) -> None:
        hints = typing.get_type_hints(MPPIConfig)
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not _matches(value, hints[f.name]):
                raise ConfigError(
                    f"MPPI config field {f.name!r} must be {describe(hints[f.name])}, "
                    f"got {value!r}."
                )

    def _check_ranges(self) -> None:
        positive = ("interval", "episode", "horizon", "first_samples", "samples", "dt")
        for name in positive:
            if getattr(self, name) <= 0:
                raise ConfigError(f"MPPI config field {name!r} must be positive.")
        for name, limit in SIZE_LIMITS.items():
            size = len(getattr(self, name)) if name == "fir_taps" else getattr(self, name)
            if size > limit:
                raise ConfigError(
                    f"MPPI config field {name!r} is {size}, above its limit of {limit} "
                    f"(the controller allocates arrays of this size before it starts; the "
                    f"original uses {_ORIGINAL_SIZES[name]})."
                )
        if self.horizon % 2:
            raise ConfigError(
                f"MPPI config field 'horizon' must be even (history periods use H/2), "
                f"got {self.horizon}."
            )
        if not 0.0 < self.discount <= 1.0:
            raise ConfigError(f"MPPI 'discount' must be in (0, 1], got {self.discount}.")
        if self.history_sigma < 0 or self.warm_sigma < 0 or self.kappa < 0:
            raise ConfigError("MPPI 'history_sigma', 'warm_sigma' and 'kappa' must be >= 0.")
        if len(self.fir_taps) == 0:
            raise ConfigError("MPPI 'fir_taps' needs at least one coefficient.")
        for name in ("reward_dir", "reward_up", "reward_vel"):
            if len(getattr(self, name)) != 3:
                raise ConfigError(f"MPPI {name!r} must have 3 components (x, y, z).")
        if self.nthread is not None and self.nthread < 1:
            raise ConfigError(f"MPPI 'nthread' must be >= 1 or None, got {self.nthread}.")
        if self.seed < 0:
            raise ConfigError(f"MPPI 'seed' must be >= 0, got {self.seed}.")

    @property
    def sim_steps(self) -> int:
        """Sim steps one evaluation takes: warm-up, the episode's updates, the main sim."""
        per_rollout = self.horizon * self.interval
        return (
            self.first_samples * per_rollout
            + self.episode * self.samples * per_rollout
            + self.episode * self.interval
        )

    def resolved_nthread(self) -> int:
        """The thread count to use (``nthread`` or every available CPU)."""
        return self.nthread if self.nthread is not None else default_nthread()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping of every field (tuples become lists)."""
        out = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            out[f.name] = list(value) if isinstance(value, tuple) else value
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> MPPIConfig:
        """Inverse of :meth:`to_dict`; unknown keys are a :class:`ConfigError`."""
        return apply_overrides(cls(), data)


def _field_names() -> list[str]:
    return [f.name for f in dataclasses.fields(MPPIConfig)]


def _matches(value: Any, hint: Any) -> bool:
    origin = typing.get_origin(hint)
    if hint is float:
        return isinstance(value, int | float) and not isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if origin is tuple:
        return isinstance(value, tuple) and all(_matches(v, float) for v in value)
    if origin in (typing.Union, types.UnionType):
        return any(_matches(value, h) for h in typing.get_args(hint))
    if hint is type(None):
        return value is None
    return isinstance(value, hint)


def _parse_text(name: str, text: str, hint: Any) -> Any:
    """Turn ``--set name=text`` into the field's type, or raise ConfigError.

    The same reader as a search backend's ``--option`` (:func:`rgdsl.settings.parse_value`),
    so both spell values alike (``false``/``False``, ``none``).
    """
    return parse_value(text, hint, name=name, what="MPPI config field")


def apply_overrides(config: MPPIConfig, overrides: Mapping[str, Any]) -> MPPIConfig:
    """A copy of ``config`` with ``overrides`` applied.

    Values may be typed (``{"samples": 32}``) or text as typed on a command line
    (``{"samples": "32"}``). Lists become tuples. Unknown names and values of the wrong type
    raise :class:`ConfigError` listing the valid fields.

    Examples
    --------
    >>> apply_overrides(MPPIConfig(), {"horizon": "32"}).horizon
    32
    """
    hints = typing.get_type_hints(MPPIConfig)
    changes: dict[str, Any] = {}
    for name, value in overrides.items():
        if name not in hints:
            raise ConfigError(
                f"{name!r} is not an MPPI config field. Fields: {', '.join(_field_names())}."
            )
        if isinstance(value, str):
            value = _parse_text(name, value, hints[name])
        elif isinstance(value, list):
            value = tuple(value)
        if hints[name] is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if isinstance(value, float) and not math.isfinite(value) and name != "max_speed":
            raise ConfigError(f"MPPI config field {name!r} must be finite, got {value!r}.")
        changes[name] = value
    return dataclasses.replace(config, **changes)
