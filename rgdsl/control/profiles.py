"""Named MPPI settings: ``paper`` (the original's), ``quick`` (screening), ``tiny`` (tests).

``quick`` keeps everything that shapes the controller's behaviour (dt, control interval,
horizon, κ, γ, σs, filter) and cuts only the sample counts and the episode length:
128 warm-up samples, 16 per update, 48 control steps (3.2 s of motion). That is about
0.23 M sim steps instead of 2.23 M (≈ 9.7× fewer). Fewer samples make each plan noisier
and a shorter episode weights the start-up more, so absolute rewards are lower and
noisier than ``paper``; the aim is to separate clearly good from clearly bad designs
before spending a paper-profile evaluation on them. ``tiny`` exists so tests run in
milliseconds and says nothing about a design.
"""

from __future__ import annotations

import dataclasses

from rgdsl.control.config import MPPIConfig
from rgdsl.diag import ConfigError

__all__ = ["PROFILES", "get_profile"]

PROFILES: dict[str, MPPIConfig] = {
    "paper": MPPIConfig(),
    "quick": MPPIConfig(first_samples=128, samples=16, episode=48),
    "tiny": MPPIConfig(first_samples=8, samples=4, episode=3, horizon=4),
}


def get_profile(name: str, *, horizon_hint: int | None = None) -> MPPIConfig:
    """The config of profile ``name``; a terrain's ``horizon_hint`` replaces the paper horizon.

    The hint (32 on the wall terrain) applies only where the profile uses the paper's
    horizon, so ``tiny`` stays tiny; an explicit ``--set horizon=…`` is applied afterwards
    and wins.
    """
    try:
        config = PROFILES[name]
    except KeyError:
        raise ConfigError(
            f"{name!r} is not an MPPI profile. Profiles: {', '.join(sorted(PROFILES))}."
        ) from None
    if horizon_hint is not None and config.horizon == MPPIConfig.horizon:
        config = dataclasses.replace(config, horizon=int(horizon_hint))
    return config
