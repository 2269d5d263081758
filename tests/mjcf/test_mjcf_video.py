"""Video and image writers (no GL needed: synthetic frames)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rgdsl.diag import ConfigError
from rgdsl.mjcf.render import RenderConfig, write_image, write_video

FRAMES = [np.full((48, 64, 3), 40 * k, dtype=np.uint8) for k in range(5)]


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_videos_are_written_by_suffix(tmp_path: Path, suffix: str) -> None:
    import imageio.v3 as iio

    path = tmp_path / f"clip{suffix}"
    write_video(path, FRAMES, fps=10)
    assert len(iio.imread(path, index=None)) == len(FRAMES)


def test_an_unknown_video_format_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"use \.mp4 or \.gif"):
        write_video(tmp_path / "clip.avi", FRAMES, fps=10)


def test_images_round_trip(tmp_path: Path) -> None:
    import imageio.v3 as iio

    write_image(tmp_path / "x.png", FRAMES[2])
    assert (iio.imread(tmp_path / "x.png") == FRAMES[2]).all()


def test_render_config_rejects_empty_images() -> None:
    with pytest.raises(ConfigError):
        RenderConfig(width=0)
