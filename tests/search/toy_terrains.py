"""Two toy "terrains" for multi-terrain tests: the toy reward, and one that favours b's.

``flat`` is :func:`rgdsl.search.toy.toy_reward`; ``ridged`` rewards two or three b's and calls
four a's in a row invalid (the toy's "unstable on ridges"), so the two disagree and a design
can be invalid on one terrain only. Both are instant and deterministic; module-level
functions, so worker processes can unpickle them.
"""

from __future__ import annotations

from typing import Any

from rgdsl.search import Outcome, SearchBackend
from rgdsl.search.objectives import Combination, MultiTerrainEvaluator, TerrainEvaluator
from rgdsl.search.toy import toy_reward
from rgdsl.store import SearchMeta


def flat(state: Any, seed: int) -> Outcome:
    return toy_reward(state, seed)


def ridged(state: Any, seed: int) -> Outcome:
    base = toy_reward(state, seed)
    if base.reward is None:
        return base
    if "aaaa" in state.graph:
        return Outcome(None, "unstable (toy: 'aaaa')")
    return Outcome(1.0 - 0.1 * (state.graph.count("b") - 3) ** 2 + 0.01 * (seed % 3), "")


TERRAINS = {"flat": flat, "ridged": ridged}


def part(name: str) -> TerrainEvaluator:
    return TerrainEvaluator(name, {"kind": "toy", "terrain": name}, TERRAINS[name])


def multi(combine: str = "mean", terrains: tuple[str, ...] = ("flat", "ridged")):
    return MultiTerrainEvaluator(
        tuple(part(t) for t in terrains), Combination.parse(combine, terrains)
    )


def meta(backend: SearchBackend, evaluator: MultiTerrainEvaluator, *, batch: int = 1):
    return SearchMeta(
        grammar_name="toy",
        grammar_hash="toy-v1",
        grammar_text="",
        terrain=",".join(evaluator.combination.terrains),
        evaluator_config=evaluator.identity(),
        search_config=backend.config_dict(),
        backend=backend.name,
        seed=0,
        batch=batch,
    )
