"""The evaluator a search runs, and what must match for stored results to be reused.

:class:`SimEvaluator` is :func:`rgdsl.exec.evaluate` as a search backend's
``evaluate(state, seed) -> Outcome``: a frozen, picklable value (worker processes and Ray tasks
receive a copy). Its :meth:`~SimEvaluator.identity` is what a results store records as its
evaluator: two searches whose identities differ never share results, so every input that
changes a reward (the MPPI constants after the profile, terrain hint and overrides are applied,
the terrain file's bytes, the actuator and contact models) is in it, and what does not
(MuJoCo threads, the seed of each evaluation) is not.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from typing import Any

from rgdsl.diag import ConfigError

__all__ = ["SimEvaluator", "terrain_hash"]


@dataclass(frozen=True)
class SimEvaluator:
    """``evaluate(state, seed) -> Outcome`` over :func:`rgdsl.exec.evaluate` (picklable)."""

    terrain: str
    profile: str
    overrides: dict[str, str] = field(default_factory=dict)
    nthread: int | None = None
    #: actuator model (``rgdsl.mjcf.ActuatorConfig.model``); part of the store's identity
    actuator: str = "bullet"

    def __call__(self, state: Any, seed: int) -> Any:
        from rgdsl.exec import evaluate
        from rgdsl.search import Outcome

        result = evaluate(
            state.graph,
            terrain=self.terrain,
            profile=self.profile,
            overrides=self.overrides,
            seed=seed,
            nthread=self.nthread,
            actuator=self.actuator,
        )
        if not result.valid or result.reward is None:
            return Outcome(None, result.reason or "invalid")
        return Outcome(float(result.reward), "")

    def identity(self) -> dict[str, Any]:
        """What must match for stored results to be reused (threads do not change results)."""
        from rgdsl.exec.evaluate import resolve_config
        from rgdsl.mjcf.actuators import ActuatorConfig
        from rgdsl.mjcf.constants import CONE, NOSLIP_ITERATIONS
        from rgdsl.terrain import load_terrain

        terrain = load_terrain(self.terrain)
        config = resolve_config(self.profile, self.overrides, terrain=terrain).to_dict()
        config.pop("seed", None)
        config.pop("nthread", None)
        return {
            "evaluator": "rgdsl.exec.evaluate",
            "profile": self.profile,
            "overrides": self.overrides,
            "terrain_hash": terrain_hash(self.terrain),
            "mppi": config,
            "actuator": ActuatorConfig.of(self.actuator).to_dict(),
            "contact": {"cone": CONE, "noslip_iterations": NOSLIP_ITERATIONS},
        }


def terrain_hash(terrain: str) -> str:
    """SHA-256 of the terrain file's bytes (a shipped name or a path).

    The hash keeps a store from reusing results simulated on an edited terrain of the same
    name, so a file that cannot be read is an error: an empty hash would let any terrain
    match any other that could not be read either.
    """
    from rgdsl.resources import resolve

    path = resolve("terrains", terrain)  # ConfigError naming the shipped terrains
    try:
        data = path.read_bytes()
    except OSError as err:
        reason = (err.strerror or str(err)).lower()
        raise ConfigError(
            f"terrain {terrain!r}: cannot read {path} ({reason}), so the search cannot record "
            f"which terrain its results belong to. Check the file and its permissions."
        ) from None
    return hashlib.sha256(data).hexdigest()
