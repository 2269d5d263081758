"""When an episode may stop early: its running reward is below a bar after enough control steps.

Most designs a search proposes stand still (a running reward of about 4.0) or fall over (below
it) from their first second on; simulating the rest of their episode buys nothing but the
certainty of a low score. A :class:`StopRule` says how long to watch (``after`` control steps,
so the start-up, when even a walker is barely moving, is never judged) and the bar the running
mean of the main sim's per-step reward must stay at or above from then on. The rule only looks:
an episode it never stops is the same episode, bit for bit, as one run without it.

The bar is a plain number here; choosing it ("not moving", or the search's best screened score
minus a margin) is the evaluator's business (:mod:`rgdsl.app.screening`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rgdsl.diag import ConfigError

__all__ = ["StopRule"]


@dataclass(frozen=True)
class StopRule:
    """Stop once, after at least ``after`` control steps, the running mean reward is below
    ``below``.

    Attributes
    ----------
    after : int
        Control steps the episode always runs (>= 1); the rule is checked after each later
        one, and after this one.
    below : float
        The bar: a running mean strictly below it stops the episode.
    """

    after: int
    below: float

    def __post_init__(self) -> None:
        if isinstance(self.after, bool) or not isinstance(self.after, int) or self.after < 1:
            raise ConfigError(
                f"an early stop needs at least 1 control step to watch before it judges the "
                f"episode, got after={self.after!r}."
            )
        if isinstance(self.below, bool) or not isinstance(self.below, int | float):
            raise ConfigError(f"an early stop's bar must be a number, got {self.below!r}.")
        if not math.isfinite(self.below):
            raise ConfigError(f"an early stop's bar must be finite, got {self.below!r}.")

    def stops(self, done: int, running_mean: float) -> bool:
        """Whether an episode with ``done`` control steps and this running mean stops now (a
        non-finite mean never stops it: divergence is the episode's own verdict)."""
        return done >= self.after and running_mean < self.below
