"""The evaluator a search runs, and what must match for stored results to be reused.

:class:`SimEvaluator` is :func:`rgdsl.exec.evaluate` as a search backend's
``evaluate(state, seed) -> Outcome``: a frozen, picklable value (worker processes and Ray tasks
receive a copy). Its :meth:`~SimEvaluator.identity` is what a results store records as its
evaluator: two searches whose identities differ never share results, so every input that
changes a reward (the MPPI constants after the profile, terrain hint and overrides are applied,
the terrain file's bytes, the actuator and contact models, the screening settings) is in
it, and what does not (MuJoCo threads, the seed of each evaluation) is not.

With a :class:`~rgdsl.app.screening.Screening` it screens each design cheaply and confirms
only promising ones at full fidelity; its outcome says which fidelity its reward is.
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass, field
from typing import Any

from rgdsl.app.screening import Screening
from rgdsl.diag import ConfigError

__all__ = ["Screening", "SimEvaluator", "terrain_hash"]


@dataclass(frozen=True)
class SimEvaluator:
    """``evaluate(state, seed) -> Outcome`` over :func:`rgdsl.exec.evaluate` (picklable)."""

    terrain: str
    profile: str
    overrides: dict[str, str] = field(default_factory=dict)
    nthread: int | None = None
    #: actuator model (``rgdsl.mjcf.ActuatorConfig.model``); part of the store's identity
    actuator: str = "bullet"
    #: contact model (a name in ``rgdsl.mjcf.CONTACT_MODELS``, or a ``ContactConfig`` field
    #: mapping); part of the store's identity
    contact: str | dict[str, Any] = "mujoco"
    #: screen every design cheaply, confirm promising ones at ``profile`` (None: no screening)
    screening: Screening | None = None
    #: the best screening score of the search so far (:meth:`against`; not in the identity)
    best_screen: float | None = None

    def against(self, best_screen: float | None) -> SimEvaluator:
        """This evaluator for a search whose best screening score so far is ``best_screen``
        (the driver calls it before each evaluation; without screening it changes nothing)."""
        if self.screening is None or best_screen == self.best_screen:
            return self
        return dataclasses.replace(self, best_screen=best_screen)

    def __call__(self, state: Any, seed: int) -> Any:
        from rgdsl.search import Outcome

        if self.screening is not None:
            return self._screened(state, seed)
        result = self._evaluate(state, seed, self.profile)
        if not result.valid or result.reward is None:
            return Outcome(None, result.reason or "invalid")
        return Outcome(float(result.reward), "")

    def _evaluate(self, state: Any, seed: int, profile: str, stop: Any = None) -> Any:
        from rgdsl.exec import evaluate

        return evaluate(
            state.graph,
            terrain=self.terrain,
            profile=profile,
            overrides=self.overrides,
            seed=seed,
            nthread=self.nthread,
            actuator=self.actuator,
            contact=self.contact,
            stop=stop,
        )

    def _screened(self, state: Any, seed: int) -> Any:
        """Screen, then confirm at full fidelity if the screen reaches the bar (see
        :mod:`rgdsl.app.screening`)."""
        from rgdsl.control.early_stop import StopRule
        from rgdsl.search import Outcome

        s = self.screening
        assert s is not None
        bar = s.bar(self.best_screen)
        name = s.screen_profile(self.profile)
        stop = None if s.stop_after is None else StopRule(s.stop_after, bar)
        first = self._evaluate(state, seed, name, stop)
        if not first.valid or first.reward is None:
            # never simulated (self-collision, a model MuJoCo refuses): so at every fidelity
            fidelity = "full" if first.sim_steps == 0 else "screen"
            return Outcome(None, first.reason or "invalid", fidelity=fidelity)
        screened = float(first.reward)
        if first.stopped_at is not None:
            why = (
                f"screened out: stopped at control step {first.stopped_at} of the {name} "
                f"profile, running reward {screened:.4f} below the bar {bar:.4f}"
            )
            return Outcome(screened, why, (), "screen", screened, first.stopped_at)
        if name == self.profile:  # the whole episode at full fidelity: it is the full result
            return Outcome(screened, "", (), "full", screened)
        if screened < bar:
            why = f"screened out: {name}-profile reward {screened:.4f} below the bar {bar:.4f}"
            return Outcome(screened, why, (), "screen", screened)
        final = self._evaluate(state, seed, self.profile)
        if not final.valid or final.reward is None:
            return Outcome(None, final.reason or "invalid", (), "full", screened)
        return Outcome(float(final.reward), "", (), "full", screened)

    def identity(self) -> dict[str, Any]:
        """What must match for stored results to be reused (threads do not change results)."""
        from rgdsl.exec.evaluate import resolve_config
        from rgdsl.mjcf.actuators import ActuatorConfig
        from rgdsl.mjcf.contact import ContactConfig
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
            "contact": ContactConfig.of(self.contact).identity(),
            # absent without screening, so every store made before it keeps its identity
            **({} if self.screening is None else {"screening": self.screening.to_dict()}),
        }

    def check(self) -> None:
        """ConfigError for screening settings that make no sense (before a store exists)."""
        if self.screening is not None:
            self.screening.check(self.profile, self.overrides, self.terrain)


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
