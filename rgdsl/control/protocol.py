"""What every controller provides, what it returns, and how to find one by name.

A controller turns an ``MjModel`` and an initial state into an episode: the inputs it chose
and the reward the main sim earned. It knows nothing of grammars or robots. Controllers are
plugins in the ``rgdsl.controllers`` entry-point group; rgdsl registers its own there.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from rgdsl import plugins
from rgdsl.diag import PluginError

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "ENTRY_POINT_GROUP",
    "ControlResult",
    "Controller",
    "ProgressFn",
    "available_controllers",
    "get_controller",
]

ENTRY_POINT_GROUP = "rgdsl.controllers"

#: ``progress(done, total)`` in control steps; called from the optimising thread.
ProgressFn = Callable[[int, int], None]


@dataclass
class ControlResult:
    """One optimised episode.

    Attributes
    ----------
    rewards : ndarray, shape (T·interval,)
        Main-sim reward after every sim step (shorter when the episode stopped early).
    mean_reward : float
        Mean of ``rewards``: the design's score. NaN when invalid.
    controls : ndarray, shape (T, nu)
        The input applied at each control step.
    valid : bool
        False when the sim diverged or the result is above the bound; ``reason`` says why.
    reason : str
        Empty when valid.
    sim_steps : int
        Sim steps taken, rollouts included.
    timings : dict of str to float
        Seconds spent in each phase: ``sample`` (drawing sequences), ``rollout`` (batched
        rollouts and their scoring), ``sim`` (of that, inside MuJoCo's C rollout call),
        ``main`` (the main sim), ``score`` (its rewards) and ``total``.
    diverged_samples : int
        Rollouts that diverged and got weight 0.
    control_interval : int
        Sim steps per control input.
    stopped_at : int or None
        The control step after which a stop rule ended the episode (``rewards`` and
        ``controls`` then cover only those steps); None when it ran to the end.
    """

    rewards: np.ndarray
    mean_reward: float
    controls: np.ndarray
    valid: bool
    reason: str = ""
    sim_steps: int = 0
    timings: dict[str, float] = field(default_factory=dict)
    diverged_samples: int = 0
    control_interval: int = 1
    stopped_at: int | None = None

    @property
    def steps_per_second(self) -> float:
        """Sim steps per wall-clock second over the whole optimisation."""
        total = self.timings.get("total", 0.0)
        return self.sim_steps / total if total > 0 else float("nan")


@runtime_checkable
class Controller(Protocol):
    """A model-predictive controller that can be looked up by name.

    Attributes
    ----------
    name : str
        Its entry-point name.
    Config : type
        Its frozen config dataclass.
    """

    name: str
    Config: type

    def optimise(
        self,
        model: mujoco.MjModel,
        initial_state: np.ndarray,
        *,
        config: Any,
        seed: int,
        progress: ProgressFn | None = None,
    ) -> ControlResult:
        """Run one episode from ``initial_state`` (FULLPHYSICS) and report it; never raises
        for a diverging sim (that is an invalid result)."""
        ...


def available_controllers() -> dict[str, str]:
    """Installed controller names → their ``module:attribute`` (imports nothing)."""
    return {name: ep.value for name, ep in plugins.available(ENTRY_POINT_GROUP).items()}


def get_controller(name: str) -> Controller:
    """An instance of the controller registered as ``name``.

    Raises
    ------
    PluginError
        When no such controller is installed, or it does not load or fit the protocol.
    """
    cls = plugins.load(ENTRY_POINT_GROUP, name)
    try:
        obj = cls()
    except Exception as err:
        raise PluginError(f"controller {name!r} could not be created: {err}") from err
    if not isinstance(obj, Controller):
        raise PluginError(f"controller {name!r} lacks name, Config or optimise().")
    return obj
