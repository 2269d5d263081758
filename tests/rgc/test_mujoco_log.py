"""Commands that run MuJoCo write nothing into the working directory (no MUJOCO_LOG.TXT).

MuJoCo's default warning handler appends every warning to ``MUJOCO_LOG.TXT`` in the current
directory; MPPI rollouts that blow up raise such warnings by the hundred. Each test runs a
fresh Python in an empty directory: the command, then an unstable step (the warning MPPI's
diverging samples raise), and looks at what the directory holds afterwards.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = """
import sys
import mujoco
import numpy as np
from rgdsl.cli.main import main

if sys.argv[1:]:
    main(sys.argv[1:], standalone_mode=False)
model = mujoco.MjModel.from_xml_string(
    '<mujoco><worldbody><body><freejoint/><geom size=".1"/></body></worldbody></mujoco>'
)
data = mujoco.MjData(model)
data.qvel[:] = 1e300  # "Nan, Inf or huge value in QVEL": the simulation is unstable
mujoco.mj_step(model, data)
"""


def _run_in(folder: Path, *argv: str) -> list[str]:
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT, *argv],
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return sorted(p.name for p in folder.iterdir())


@pytest.fixture
def empty_cwd(tmp_path: Path) -> Path:
    folder = tmp_path / "cwd"
    folder.mkdir()
    return folder


def test_an_unstable_step_outside_rgc_writes_mujoco_log(empty_cwd: Path) -> None:
    """The hazard itself, so the tests below can fail."""
    assert _run_in(empty_cwd) == ["MUJOCO_LOG.TXT"]


def test_rgc_eval_leaves_the_working_directory_empty(empty_cwd: Path, inputs: dict) -> None:
    design = str(inputs["design"])
    argv = ("eval", design, "--profile", "tiny", "-j", "1", "--set", "episode=1")
    assert _run_in(empty_cwd, *argv) == []


def test_rgc_export_leaves_the_working_directory_empty(empty_cwd: Path, inputs: dict) -> None:
    assert _run_in(empty_cwd, "export", str(inputs["design"]), "-o", "/dev/null") == []
