"""rgdsl.search: design search backends (random, MCTS, GHS) and the driver that runs them.

Backends are found through the ``rgdsl.search_backends`` entry-point group
(:func:`get_backend`), so third-party backends plug in the same way as the built-ins. torch is
imported only by the GHS backend, when it is loaded.
"""

from __future__ import annotations

from rgdsl.search.base import (
    Evaluator,
    FaultPolicy,
    Outcome,
    Progress,
    Proposal,
    SearchBackend,
    SearchSummary,
    TerrainOutcome,
    eval_seed,
    run_search,
)
from rgdsl.search.space import DesignSpace, DesignState, GrammarSpace, replay

__all__ = [
    "DesignSpace",
    "DesignState",
    "Evaluator",
    "FaultPolicy",
    "GrammarSpace",
    "Outcome",
    "Progress",
    "Proposal",
    "SearchBackend",
    "SearchSummary",
    "TerrainOutcome",
    "available_backends",
    "eval_seed",
    "get_backend",
    "replay",
    "run_search",
]

GROUP = "rgdsl.search_backends"


def available_backends() -> list[str]:
    """Names of the installed search backends (nothing is imported)."""
    from rgdsl.plugins import available

    return sorted(available(GROUP))


def get_backend(name: str) -> type[SearchBackend]:
    """The backend class registered as ``name``; PluginError listing the installed ones."""
    from rgdsl.plugins import load

    return load(GROUP, name, base=SearchBackend)
