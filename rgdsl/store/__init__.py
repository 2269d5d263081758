"""rgdsl.store: crash-proof results stores (one SQLite file per search) and CSV exchange."""

from rgdsl.store.records import (
    Checkpoint,
    EvaluationRecord,
    SearchMeta,
    TrainingRecord,
)
from rgdsl.store.sqlite import Store

__all__ = ["Checkpoint", "EvaluationRecord", "SearchMeta", "Store", "TrainingRecord"]
