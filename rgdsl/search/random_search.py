"""Random search, as the original's baseline (docs/compatibility.md §6.2).

Each iteration makes up to ``max_tries`` attempts. An attempt is a random walk from the initial
graph that picks *uniformly among the applicable rules* at each step until none applies (the
design is complete) or the depth limit is reached. A walk that ends incomplete fails without
being evaluated; a complete one is proposed, and an invalid result (self-collision, reward above
the cap) fails too. The iteration ends at the first valid result, or after ``max_tries``
failures with none.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from rgdsl.search import checkpoint as ck
from rgdsl.search.base import Outcome, Proposal, SearchBackend
from rgdsl.search.space import DesignState
from rgdsl.settings import bounded, check_bounds

__all__ = ["RandomSearch", "RandomSearchConfig", "random_walk"]


@dataclass(frozen=True)
class RandomSearchConfig:
    """``max_tries``: attempts per iteration (the original's 1000)."""

    max_tries: int = bounded(1000, 1)

    def __post_init__(self) -> None:
        check_bounds(self, "random search setting")


def random_walk(space: Any, rng: Any, start: DesignState | None = None) -> DesignState:
    """Apply uniformly random applicable rules from ``start`` until none applies."""
    state = space.initial() if start is None else start
    while True:
        actions = space.actions(state)
        if not actions:
            return state
        state = space.step(state, actions[int(rng.integers(len(actions)))])


class RandomSearch(SearchBackend):
    """Uniform random derivations, resampling invalid designs (module docstring)."""

    name = "random"
    Config = RandomSearchConfig

    def __init__(self, space: Any, config: RandomSearchConfig | None = None, *, seed: int = 0):
        super().__init__(space, config, seed=seed)
        self.tries = 0
        self.proposed = False

    def propose(self) -> Proposal | None:
        while True:
            state = random_walk(self.space, self.rng)
            if self.space.is_complete(state):
                self.proposed = True
                return Proposal(state, self.iterations_done)
            self.tries += 1
            if self.tries >= self.config.max_tries:
                if not self.proposed:
                    return None  # max_tries walks, none complete: no design is reachable
                self._end_iteration()

    def observe(self, proposal: Proposal, outcome: Outcome) -> None:
        # With -j N, N walks are out at once. Walks are independent draws, so whichever comes
        # back valid ends the *current* iteration and an invalid one is a failed try of it,
        # as in a serial run; no worker's result is wasted. (A proposal's ``iteration`` is
        # the one current when it was proposed.)
        self.tries += 1
        if outcome.valid or self.tries >= self.config.max_tries:
            self._end_iteration()

    def _end_iteration(self) -> None:
        self.iterations_done += 1
        self.tries = 0
        self.proposed = False

    def get_state(self) -> dict[str, Any]:
        return {"tries": self.tries, "proposed": self.proposed}

    def set_state(self, state: dict[str, Any]) -> None:
        tries = ck.as_int(ck.field(state, "tries", "state"), "state.tries", low=0)
        proposed = ck.as_bool(ck.field(state, "proposed", "state"), "state.proposed")
        self.tries, self.proposed = tries, proposed
