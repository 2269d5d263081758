"""rgdsl.store: crash-proof results stores (one SQLite file per search) and CSV exchange."""

from rgdsl.store.records import (
    Checkpoint,
    EvaluationRecord,
    SearchMeta,
    TerrainResult,
    TrainingRecord,
    evaluator_key,
)
from rgdsl.store.sqlite import Store

__all__ = [
    "Checkpoint",
    "EvaluationRecord",
    "SearchMeta",
    "Store",
    "TerrainResult",
    "TrainingRecord",
    "evaluator_key",
]
