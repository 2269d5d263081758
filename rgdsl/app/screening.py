"""Screen then confirm: a cheap evaluation of every design, a full one only of promising ones.

Most designs a search proposes are hopeless: on the standard grammar most stand still (a
reward of exactly 4.000) or fall over. :class:`Screening` is an option of the search's
evaluator (:class:`~rgdsl.app.evaluator.SimEvaluator`) that spends a full evaluation only on
designs that may beat what the search has already found (successive halving with two rungs):

1. **Screen** every design with a cheap fidelity: the ``profile`` (e.g. ``quick`` under a
   ``paper`` search; ``None`` keeps the search's own) and/or an **early stop**: after
   ``stop_after`` control steps the episode ends as soon as its running mean reward falls
   below the *bar*.
2. **Confirm** a design whose screening score reaches the bar with a full evaluation (the
   search's profile, no early stop, the same seed). Where the screen *was* the full evaluation
   (the same profile, not stopped), it is kept as it is.

The bar is ``max(floor, best_screen - margin)``: ``floor`` says "not moving" (standing still
upright scores 4.0, so the default 4.01 asks for some forward motion) and ``best_screen`` is
the best screening score the search has seen so far, handed to each evaluation by the driver
(:meth:`SimEvaluator.against`). Both rungs use the same bar, so an episode stopped early is
never confirmed. The bar judges a *running* mean from ``stop_after`` steps on, and a walker's
running mean lags its final score (measured on the ``legged`` grammar at the quick profile:
two walkers that ended at 4.14 and 4.24 were at 3.95 after 8 and 12 control steps, 4.04 and
4.09 after 16), so choose ``stop_after`` past the start-up (16 of the quick profile's 48) and
a margin wider than that lag (default 0.2).

A screened-out design has no score: the store keeps its screening score apart (``fidelity``
``screen``, see :class:`~rgdsl.store.records.EvaluationRecord`), so rankings and curves show
full-fidelity rewards only. The backend learns from the full reward where there is one and the
screening score otherwise: a screened-out design is below the bar either way, which is all a
backend needs to steer away from it, and it costs nothing more to tell it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from rgdsl.diag import ConfigError

__all__ = ["DEFAULT_FLOOR", "DEFAULT_MARGIN", "Screening", "screening_from_options"]

#: the "not moving" bar: standing still upright scores exactly 4.0
DEFAULT_FLOOR = 4.01
#: how far below the best screening score so far a design may be and still be confirmed
DEFAULT_MARGIN = 0.2


@dataclass(frozen=True)
class Screening:
    """How a search screens its designs (module docstring).

    Attributes
    ----------
    profile : str or None
        MPPI profile of the screen (e.g. ``quick``); None: the search's own profile, which
        then needs ``stop_after`` (early stop alone).
    stop_after : int or None
        Control steps every screening episode runs before the bar may stop it; None: no early
        stop (the screen runs its whole, cheaper, episode).
    floor : float
        The lowest bar: a running mean or screening score below it is "not moving".
    margin : float
        The bar is at most this far below the best screening score so far (>= 0).
    """

    profile: str | None = None
    stop_after: int | None = None
    floor: float = DEFAULT_FLOOR
    margin: float = DEFAULT_MARGIN

    def bar(self, best_screen: float | None) -> float:
        """The score a design's screen must reach, given the best screening score so far."""
        if best_screen is None:
            return self.floor
        return max(self.floor, best_screen - self.margin)

    def screen_profile(self, final_profile: str) -> str:
        return self.profile if self.profile is not None else final_profile

    def to_dict(self) -> dict[str, Any]:
        """The store's record of it: part of the evaluator identity (a screened search and an
        unscreened one never share results)."""
        return asdict(self)

    def check(self, final_profile: str, overrides: Any, terrain: Any) -> None:
        """ConfigError for settings that make no sense for a search at ``final_profile``: a
        screen that costs as much as the full evaluation, an early stop that can never fire,
        a bar no valid design can reach."""
        from rgdsl.exec.evaluate import resolve_config

        for name, value in (("floor", self.floor), ("margin", self.margin)):
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ConfigError(f"the screening {name} must be a number, got {value!r}.")
            if not math.isfinite(value):
                raise ConfigError(f"the screening {name} must be finite, got {value!r}.")
        if self.margin < 0:
            raise ConfigError(
                f"the screening margin is {self.margin}, below 0: a design would have to beat "
                f"the best screening score so far by {-self.margin} to be confirmed, so the "
                f"best one never is. Give a margin >= 0 (default {DEFAULT_MARGIN})."
            )
        final = resolve_config(final_profile, overrides, terrain=terrain)
        if self.floor >= final.result_bound:
            raise ConfigError(
                f"the screening floor {self.floor} is not below the result bound "
                f"{final.result_bound} (a reward above it is an invalid result), so every "
                f"design would be screened out. Give a floor below it: standing still scores "
                f"4.0 (default {DEFAULT_FLOOR})."
            )
        name = self.screen_profile(final_profile)
        screen = resolve_config(name, overrides, terrain=terrain)
        if name != final_profile and screen.sim_steps >= final.sim_steps:
            raise ConfigError(
                f"screening with the {name!r} profile ({screen.sim_steps:,} sim steps per "
                f"evaluation) costs as much as the final {final_profile!r} profile "
                f"({final.sim_steps:,}) or more, so it saves nothing. Screen with a cheaper "
                f"profile (e.g. --screen quick under --profile paper), or use --stop-after "
                f"alone."
            )
        if self.stop_after is None:
            if name == final_profile:
                raise ConfigError(
                    f"screening with the search's own profile {final_profile!r} and no early "
                    f"stop screens nothing. Give --stop-after K (control steps), or a cheaper "
                    f"--screen profile (e.g. quick under --profile paper)."
                )
            return
        if (
            isinstance(self.stop_after, bool)
            or not isinstance(self.stop_after, int)
            or not 1 <= self.stop_after < screen.episode
        ):
            raise ConfigError(
                f"--stop-after {self.stop_after}: an early stop is judged after K control "
                f"steps, 1 <= K < {screen.episode} (the {name!r} profile's episode), or it "
                f"can never stop an episode."
            )


def screening_from_options(
    profile: str | None,
    stop_after: int | None,
    floor: float | None,
    margin: float | None,
) -> Screening | None:
    """The screening ``rgc search --screen/--stop-after/--screen-floor/--screen-margin``
    ask for (``None``: none); ConfigError for a floor or margin without a screen."""
    if profile is None and stop_after is None:
        if floor is not None or margin is not None:
            given = "--screen-floor" if floor is not None else "--screen-margin"
            raise ConfigError(
                f"{given} sets the bar of a screening search; give --screen PROFILE and/or "
                f"--stop-after K too, or leave {given} out."
            )
        return None
    return Screening(
        profile=profile,
        stop_after=stop_after,
        floor=DEFAULT_FLOOR if floor is None else floor,
        margin=DEFAULT_MARGIN if margin is None else margin,
    )
