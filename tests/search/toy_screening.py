"""A toy screening evaluator for the driver's screening tests: instant, deterministic, picklable.

Its "full" evaluation is :func:`rgdsl.search.toy.toy_reward`; its screen is that reward plus
``offset`` (a cheap fidelity that scores on another scale, as the quick profile does against
the paper's). A screen below the bar ``max(floor, best_screen - margin)`` is screened out;
the reason carries the ``best_screen`` the driver handed it, so a test can read what each
evaluation was told.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from rgdsl.search import Outcome
from rgdsl.search.toy import toy_reward


@dataclass(frozen=True)
class ToyScreen:
    floor: float = 0.0
    margin: float = 0.05
    offset: float = 5.0
    best_screen: float | None = None

    def against(self, best_screen: float | None) -> ToyScreen:
        return replace(self, best_screen=best_screen)

    def __call__(self, state: Any, seed: int) -> Outcome:
        full = toy_reward(state, seed)
        told = f"told {self.best_screen!r}"
        if full.reward is None:
            return Outcome(None, f"{full.reason}; {told}")
        screen = full.reward + self.offset
        bar = (
            self.floor
            if self.best_screen is None
            else max(self.floor, self.best_screen - self.margin)
        )
        if screen < bar:
            return Outcome(screen, f"screened out below {bar:.3f}; {told}", (), "screen", screen)
        return Outcome(full.reward, told, (), "full", screen)


def identity() -> dict[str, Any]:
    return {"kind": "toy-screen"}
