"""The end of scripts/main-job.sh: the best design's speed, in a sentence a newcomer reads."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from click.testing import CliRunner
from rgdsl.cli.main import main

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "scripts" / "main-job.sh"
FROZEN_LAKE = "0,1,1,1,6,7,10,11,13,2,4,3,4,16,8,14,4,8,3,15,15,5,3,9,8"


def test_the_main_job_ends_with_the_best_designs_speed(tmp_path: Path) -> None:
    text = SCRIPT.read_text()
    tail = text[text.index("# The best design once more") :]
    tail = tail.replace("--profile quick", "--profile tiny")  # the same lines, cheaper
    design = tmp_path / "best.json"
    args = ["derive", "standard", "--indices", FROZEN_LAKE, "-o", str(design)]
    assert CliRunner().invoke(main, args).exit_code == 0
    (tmp_path / ".venv").symlink_to(Path(sys.executable).parent.parent)
    (tmp_path / "out").mkdir()
    script = f"set -euo pipefail\nbest={design}\n{tail}"
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    done = subprocess.run(
        ["bash", "-c", script], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    last = done.stdout.strip().splitlines()[-1]
    pattern = (
        r"The best design moves at [+-]\d+\.\d{3} m/s \(reward \d+\.\d{4}; "
        r"4\.00 = standing still, 6\.00 = walking at 1 m/s\)\."
    )
    assert re.fullmatch(pattern, last), last
