"""Replays of an evaluation's recorded controls (``rgdsl.app.replays``)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from rgdsl.app.replays import forward_speed_of, write_video_of
from rgdsl.diag import ConfigError
from rgdsl.exec import evaluate

#: The original README's FrozenLake design as rule indices.
FROZEN_LAKE = [0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]


def test_a_result_that_was_never_simulated_has_no_video(tmp_path: Path) -> None:
    result = SimpleNamespace(controls=np.zeros((0, 4)), reason="self-collision at the start")
    with pytest.raises(ConfigError, match=r"no video: .*\(self-collision at the start\)"):
        write_video_of(None, "flat", result, tmp_path / "x.gif")
    assert not (tmp_path / "x.gif").exists()


def test_a_replay_is_the_evaluated_episode_so_its_speed_is_repeatable() -> None:
    from rgdsl.derive import replay, replay_indices
    from rgdsl.lang import load_grammar

    grammar = load_grammar("standard")
    design = replay(grammar, replay_indices(grammar, FROZEN_LAKE))
    result = evaluate(design, terrain="flat", profile="tiny", nthread=1)
    assert result.valid and len(result.controls), result.reason
    first = forward_speed_of(design, "flat", result)
    assert np.isfinite(first) and forward_speed_of(design, "flat", result) == first
