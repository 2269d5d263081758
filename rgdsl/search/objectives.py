"""Several terrains as one objective: the combination a backend learns from.

A multi-terrain evaluation is a set of single-terrain evaluations (one per terrain, each with
the evaluation's seed), combined into the one number every backend sees, so random search,
MCTS and GHS work unchanged. Each part keeps its own result and is stored under its own
single-terrain evaluator identity (:class:`~rgdsl.store.TerrainResult`), so a finished search
can be scored again with another combination without simulating (:func:`rescore`).

Combinations (:class:`Combination`, text as ``--combine`` takes it):

- ``mean``: the mean reward over the terrains;
- ``min``: the worst terrain's reward (a design is as good as its worst terrain);
- ``weighted:0.7,0.3``: the weighted sum ``0.7·r₁ + 0.3·r₂``, one non-negative weight per
  terrain in the order the terrains are given (the original code's two-task GHS objective).
  The weights are used as given, not normalised, so weights summing to 1 keep the reward
  scale (4.00 standing still, 6.00 walking at 1 m/s).

A result invalid on any terrain makes the combination invalid, its reason naming the terrain.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from rgdsl.diag import ConfigError
from rgdsl.search.base import Outcome, TerrainOutcome
from rgdsl.search.space import DesignState
from rgdsl.store import EvaluationRecord, Store, TerrainResult, evaluator_key

__all__ = [
    "COMBINATIONS",
    "Combination",
    "MultiTerrainEvaluator",
    "TerrainEvaluator",
    "parse_terrains",
    "rescore",
]

#: the combination kinds ``--combine`` accepts
COMBINATIONS = ("mean", "min", "weighted")


def parse_terrains(text: str, *, option: str = "--terrain") -> tuple[str, ...]:
    """``"flat,ridged"`` as ``("flat", "ridged")``; ConfigError for an empty name or a repeat."""
    names = tuple(part.strip() for part in text.split(","))
    if not text.strip() or any(not name for name in names):
        raise ConfigError(
            f"{option} {text!r}: expected terrain names separated by commas, e.g. "
            f"{option} flat,ridged (see `rgc terrains`)."
        )
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise ConfigError(
            f"{option} {text!r}: {', '.join(map(repr, repeated))} is listed twice; name each "
            f"terrain once."
        )
    return names


@dataclass(frozen=True)
class Combination:
    """How per-terrain rewards become one (see the module docstring)."""

    kind: str
    terrains: tuple[str, ...]
    weights: tuple[float, ...] = ()

    @classmethod
    def parse(cls, text: str, terrains: Sequence[str], *, option: str = "--combine") -> Combination:
        """``mean``, ``min`` or ``weighted:W1,W2,...`` for ``terrains``; ConfigError naming
        the problem (an unknown kind, the wrong number of weights, a negative one)."""
        terrains = tuple(terrains)
        kind, sep, rest = text.strip().partition(":")
        kind = kind.strip().lower()
        if kind not in COMBINATIONS:
            raise ConfigError(
                f"{option} {text!r}: unknown combination {kind!r}; use mean, min or "
                f"weighted:W1,W2,... (one weight per terrain)."
            )
        if kind != "weighted":
            if sep:
                raise ConfigError(
                    f"{option} {text!r}: {kind} takes no weights; weights go with "
                    f"weighted:W1,W2,..."
                )
            return cls(kind, terrains)
        listed = ", ".join(terrains)
        if not rest.strip():
            raise ConfigError(
                f"{option} {text!r}: give one weight per terrain ({listed}), e.g. "
                f"weighted:{','.join(['0.5'] * max(len(terrains), 2))}."
            )
        weights = []
        for item in rest.split(","):
            try:
                value = float(item)
            except ValueError:
                raise ConfigError(
                    f"{option} {text!r}: weight {item.strip()!r} is not a number."
                ) from None
            if not math.isfinite(value) or value < 0:
                raise ConfigError(
                    f"{option} {text!r}: weight {item.strip()} must be a finite number >= 0."
                )
            weights.append(value)
        if len(weights) != len(terrains):
            raise ConfigError(
                f"{option} {text!r}: {len(weights)} weight(s) for {len(terrains)} terrain(s) "
                f"({listed}); give exactly one weight per terrain, in that order."
            )
        if not any(weights):
            raise ConfigError(f"{option} {text!r}: at least one weight must be above 0.")
        return cls(kind, terrains, tuple(weights))

    @property
    def spec(self) -> str:
        """The text :meth:`parse` reads back (``weighted:0.7,0.3``)."""
        if self.kind != "weighted":
            return self.kind
        return "weighted:" + ",".join(f"{w:g}" for w in self.weights)

    def value(self, rewards: Sequence[float]) -> float:
        """The combination of one valid reward per terrain, in :attr:`terrains` order."""
        if len(rewards) != len(self.terrains):
            raise ValueError(f"{len(rewards)} rewards for {len(self.terrains)} terrains")
        if self.kind == "mean":
            return math.fsum(rewards) / len(rewards)
        if self.kind == "min":
            return min(rewards)
        return math.fsum(w * r for w, r in zip(self.weights, rewards, strict=True))

    def outcome(self, parts: Sequence[TerrainOutcome]) -> Outcome:
        """The combined outcome of one part per terrain (in :attr:`terrains` order), which it
        carries along; invalid if any part is, with a reason naming each invalid terrain
        (``invalid on flat, ridged: self-collision ...`` where they agree)."""
        bad: dict[str, list[str]] = {}  # reason -> terrains (one reason is usually all's)
        for p in parts:
            if p.reward is None:
                bad.setdefault(p.reason or "invalid", []).append(p.terrain)
        if bad:
            reason = "; ".join(f"invalid on {', '.join(ts)}: {why}" for why, ts in bad.items())
            return Outcome(None, reason, tuple(parts))
        return Outcome(self.value([p.reward for p in parts]), "", tuple(parts))  # type: ignore[misc]


@dataclass(frozen=True)
class TerrainEvaluator:
    """One terrain's single-terrain evaluator: its label, identity and ``evaluate``."""

    terrain: str
    identity: dict[str, Any]
    evaluate: Callable[[DesignState, int], Outcome]

    @property
    def key(self) -> str:
        return evaluator_key(self.identity)


@dataclass(frozen=True)
class MultiTerrainEvaluator:
    """``evaluate(state, seed) -> Outcome`` on every terrain, combined (picklable when its
    parts are). Every terrain is simulated, even after one is invalid: the per-terrain rows
    are what Pareto fronts and re-scoring read."""

    parts: tuple[TerrainEvaluator, ...]
    combination: Combination

    def __post_init__(self) -> None:
        labels = tuple(p.terrain for p in self.parts)
        if labels != self.combination.terrains:
            raise ConfigError(
                f"the combination is for terrains {', '.join(self.combination.terrains)}, the "
                f"evaluators are for {', '.join(labels)}"
            )

    def __call__(self, state: DesignState, seed: int) -> Outcome:
        results = []
        for part in self.parts:
            start = time.perf_counter()
            out = part.evaluate(state, seed)
            results.append(
                TerrainOutcome(
                    part.terrain, part.key, out.reward, out.reason, time.perf_counter() - start
                )
            )
        return self.combination.outcome(results)

    def identity(self) -> dict[str, Any]:
        """The store's ``evaluator_config`` for this search (see
        :meth:`rgdsl.store.SearchMeta.terrain_evaluators`): the combination is part of it,
        since the backend learned from the combined numbers."""
        return {
            "combine": self.combination.spec,
            "terrains": [{"terrain": p.terrain, "identity": p.identity} for p in self.parts],
        }


def rescore(store: Store, combination: Combination) -> list[tuple[EvaluationRecord, Outcome]]:
    """Every evaluation of ``store`` with its outcome under ``combination``, from the stored
    per-terrain results (nothing is simulated).

    An evaluation's part on a terrain is the result with its seed; a terrain added later by
    ``rgc eval-store`` evaluated each design once (at its first evaluation's seed), so
    failing that, the design's first result on that terrain. A terrain without any result for
    the design makes the evaluation invalid (``not evaluated on wall``). StoreError if the
    store holds no results for one of the combination's terrains.
    """
    from rgdsl.diag import StoreError

    known = {label: key for label, key, _ in store.evaluators()}
    missing = [t for t in combination.terrains if t not in known]
    if missing:
        raise StoreError(
            f"{store.path}: no results for terrain(s) {', '.join(map(repr, missing))}; it has "
            f"{', '.join(map(repr, known)) or 'none'}. Add them with `rgc eval-store "
            f"{store.path} --terrain {','.join(missing)}`."
        )
    exact: dict[tuple[str, str, int], TerrainResult] = {}
    first: dict[tuple[str, str], TerrainResult] = {}
    for r in store.iter_terrain_results():
        exact.setdefault((r.design_hash, r.evaluator, r.eval_seed), r)
        first.setdefault((r.design_hash, r.evaluator), r)
    out = []
    for rec in store.iter_evaluations():
        parts = []
        for terrain in combination.terrains:
            key = known[terrain]
            found = exact.get((rec.design_hash, key, rec.eval_seed)) or first.get(
                (rec.design_hash, key)
            )
            if found is None:
                parts.append(TerrainOutcome(terrain, key, None, "not evaluated"))
            else:
                parts.append(
                    TerrainOutcome(terrain, key, found.reward, found.reason, found.wall_time)
                )
        out.append((rec, combination.outcome(parts)))
    return out
