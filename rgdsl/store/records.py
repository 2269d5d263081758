"""The rows of a results store: what one search is, one evaluation, one training step.

A :class:`SearchMeta` identifies a search; resuming checks the stored one against the new one
field by field (:meth:`SearchMeta.mismatches`), so a store is never continued by a different
search. An :class:`EvaluationRecord` is written the moment its evaluation finishes, with one
:class:`TerrainResult` per terrain it was simulated on.

Per-terrain results are keyed by their single-terrain evaluator identity
(:func:`evaluator_key`), not by the search: a multi-terrain evaluation is a set of
single-terrain evaluations, so a design simulated on ``wall`` with the same evaluator settings
and seed is the same result whichever search (or ``rgc eval-store``) asked for it, and a
combined score is computed when the rows are read.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import MISSING, asdict, dataclass, field, fields
from datetime import UTC, datetime
from typing import Any

__all__ = [
    "FIDELITIES",
    "IDENTITY_FIELDS",
    "Checkpoint",
    "EvaluationRecord",
    "SearchMeta",
    "TerrainResult",
    "TrainingRecord",
    "evaluator_key",
    "now_iso",
]


#: what can have produced an evaluation's result (see :class:`EvaluationRecord`)
FIDELITIES = ("full", "screen")


def now_iso() -> str:
    return datetime.now(UTC).isoformat(timespec="milliseconds")


#: fields of :class:`SearchMeta` that must agree for a store to be resumed
IDENTITY_FIELDS = (
    "grammar_hash",
    "terrain",
    "evaluator_config",
    "search_config",
    "backend",
    "seed",
    "batch",
)


@dataclass(frozen=True)
class SearchMeta:
    """Everything that defines a search (and a little provenance).

    ``evaluator_config`` and ``search_config`` are JSON-able dicts; ``batch`` is the number of
    proposals in flight at once (``-j``), which changes the proposal order and so the search.
    """

    grammar_name: str
    grammar_hash: str
    grammar_text: str
    terrain: str
    evaluator_config: dict[str, Any]
    search_config: dict[str, Any]
    backend: str
    seed: int
    batch: int = 1
    created: str = field(default_factory=now_iso)
    rgdsl_version: str = ""

    def to_rows(self) -> dict[str, str]:
        """``{key: JSON text}`` for the store's ``meta`` table."""
        return {k: json.dumps(v, sort_keys=True) for k, v in asdict(self).items()}

    @classmethod
    def from_rows(cls, rows: dict[str, Any]) -> SearchMeta:
        """The meta of a store's ``meta`` rows; ValueError naming the first bad key.

        Unknown keys are ignored (a newer rgdsl may add some); every known key must hold JSON
        of its field's type, and those without a default must be present.
        """
        values: dict[str, Any] = {}
        for f in fields(cls):
            if f.name not in rows:
                if f.default is MISSING and f.default_factory is MISSING:
                    raise ValueError(f"key {f.name!r} is missing")
                continue
            text = rows[f.name]
            try:
                value = json.loads(text)
            except (TypeError, ValueError, RecursionError):
                raise ValueError(f"key {f.name!r} does not hold JSON") from None
            kind, what = _META_TYPES.get(f.name, (object, "a value"))
            if not isinstance(value, kind) or isinstance(value, bool):
                raise ValueError(f"key {f.name!r} should hold {what}")
            values[f.name] = value
        if values.get("batch", 1) < 1:
            raise ValueError(f"key 'batch' holds {values['batch']}, not a batch size (>= 1)")
        return cls(**values)

    def terrain_evaluators(self) -> list[tuple[str, dict[str, Any]]]:
        """``[(terrain label, single-terrain evaluator identity)]`` of this search.

        A multi-terrain search records ``evaluator_config = {"combine": ..., "terrains":
        [{"terrain": label, "identity": {...}}, ...]}``; any other config is one terrain's,
        ``meta.terrain``'s (every store written before multi-terrain searches existed).
        """
        parts = self.evaluator_config.get("terrains")
        if isinstance(parts, list) and "combine" in self.evaluator_config:
            out = []
            for part in parts:
                if not (
                    isinstance(part, dict)
                    and isinstance(part.get("terrain"), str)
                    and isinstance(part.get("identity"), dict)
                ):
                    raise ValueError(
                        "key 'evaluator_config' lists a terrain that is not "
                        '{"terrain": NAME, "identity": {...}}'
                    )
                out.append((part["terrain"], part["identity"]))
            if not out:
                raise ValueError("key 'evaluator_config' lists no terrain")
            return out
        return [(self.terrain, self.evaluator_config)]

    @property
    def combine(self) -> str | None:
        """The combination a multi-terrain search scores with (``None``: one terrain)."""
        value = self.evaluator_config.get("combine")
        return value if isinstance(value, str) and "terrains" in self.evaluator_config else None

    def mismatches(self, other: SearchMeta) -> list[str]:
        """Human-readable differences in the identity fields (empty when compatible)."""
        out = []
        for name in IDENTITY_FIELDS:
            out.extend(_differences(name, getattr(self, name), getattr(other, name)))
        return out


#: the JSON type of each meta key, and how a message names it
_META_TYPES: dict[str, tuple[type, str]] = {
    "grammar_name": (str, "a string"),
    "grammar_hash": (str, "a string"),
    "grammar_text": (str, "a string"),
    "terrain": (str, "a string"),
    "evaluator_config": (dict, "a JSON object"),
    "search_config": (dict, "a JSON object"),
    "backend": (str, "a string"),
    "seed": (int, "an integer"),
    "batch": (int, "an integer"),
    "created": (str, "a string"),
    "rgdsl_version": (str, "a string"),
}


def _canon(value: Any) -> str:
    return json.dumps(value, sort_keys=True)


def _differences(name: str, mine: Any, theirs: Any) -> list[str]:
    """One line per differing leaf: a truncated dump of two whole configs hides which of their
    keys differs (a resume with another --profile showed two cut-off JSON objects)."""
    if _canon(mine) == _canon(theirs):
        return []
    if isinstance(mine, dict) and isinstance(theirs, dict):
        out = []
        for key in sorted(set(mine) | set(theirs), key=str):
            if key not in mine:
                out.append(f"{name}.{key}: the store has none, this run has {_short(theirs[key])}")
            elif key not in theirs:
                out.append(f"{name}.{key}: the store has {_short(mine[key])}, this run has none")
            else:
                out.extend(_differences(f"{name}.{key}", mine[key], theirs[key]))
        return out
    return [f"{name}: store has {_short(mine)}, this run has {_short(theirs)}"]


def _short(value: Any) -> str:
    text = _canon(value)
    return text if len(text) <= 120 else text[:117] + "..."


@dataclass(frozen=True)
class EvaluationRecord:
    """One finished evaluation.

    ``eval_index`` numbers evaluations 0, 1, ... in proposal order (the replay order);
    ``iteration`` is the backend iteration it belongs to (random and MCTS retry invalid designs
    within one iteration). ``reward`` is ``None`` for an invalid design, with ``reason``.
    ``reused_from`` is the eval_index whose stored result was reused instead of simulating.

    ``fidelity`` says what produced ``reward``: ``"full"`` (a full evaluation; every store
    without screening holds only these) or ``"screen"`` (a screening search found the design
    not worth a full evaluation, so it has *no score*: ``reward`` is ``None`` and the
    screening score is ``screen_reward``, with the reason it was screened out). A screened
    evaluation that earned its full one is ``"full"`` and keeps both numbers; ``stopped_at``
    is the control step an early stop ended the screening episode at. So whatever reads
    ``reward`` (rankings, curves, reports) never sees a screening score.
    """

    eval_index: int
    iteration: int
    design_hash: str
    rule_names: tuple[str, ...]
    rule_indices: tuple[int, ...]
    reward: float | None
    reason: str
    eval_seed: int
    wall_time: float = 0.0
    worker: str = ""
    finished_at: str = field(default_factory=now_iso)
    reused_from: int | None = None
    info: dict[str, Any] = field(default_factory=dict)
    fidelity: str = "full"
    screen_reward: float | None = None
    stopped_at: int | None = None

    @property
    def valid(self) -> bool:
        return self.reward is not None

    @property
    def screened_out(self) -> bool:
        """A valid design the screen judged not worth a full evaluation (it has no score)."""
        return self.fidelity == "screen" and self.screen_reward is not None


def evaluator_key(identity: dict[str, Any]) -> str:
    """A short stable name of a single-terrain evaluator identity (its canonical JSON's
    SHA-256, 16 hex digits): the key its results are stored under."""
    return hashlib.sha256(_canon(identity).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class TerrainResult:
    """One design simulated on one terrain by one evaluator with one seed.

    ``terrain`` is the label the store knows the evaluator by (``flat``, or a terrain file's
    path as given); ``evaluator`` its :func:`evaluator_key`. ``eval_index`` is the search
    evaluation the result was made for, ``None`` for one added later by ``rgc eval-store``.
    ``reward`` is ``None`` for an invalid result, with ``reason``.
    """

    design_hash: str
    terrain: str
    evaluator: str
    eval_seed: int
    reward: float | None
    reason: str = ""
    eval_index: int | None = None
    wall_time: float = 0.0
    worker: str = ""
    finished_at: str = field(default_factory=now_iso)

    @property
    def valid(self) -> bool:
        return self.reward is not None


@dataclass(frozen=True)
class TrainingRecord:
    """One learning phase (GHS): mean training loss and the evaluated design's prediction error."""

    iteration: int
    loss: float
    prediction_error: float
    epsilon: float | None = None


@dataclass(frozen=True)
class Checkpoint:
    """A backend's saved state, valid before evaluation ``next_index``."""

    next_index: int
    iterations_done: int
    backend: str
    state: bytes
    created: str = field(default_factory=now_iso)
