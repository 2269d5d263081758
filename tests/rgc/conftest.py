"""Fixtures of the command-line tests: real inputs for every command, and bad output paths."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
from cli_helpers import FROZEN_LAKE, TINY_DOT, rgc


def _can_create_in(folder: Path) -> bool:
    try:
        fd, name = tempfile.mkstemp(dir=folder)
    except OSError:
        return False
    os.close(fd)
    os.unlink(name)
    return True


@pytest.fixture(scope="session")
def inputs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A design file, a results store with valid rows, and a DOT grammar, made once."""
    root = tmp_path_factory.mktemp("inputs")
    design = root / "design.json"
    out = rgc("derive", "standard", "--indices", FROZEN_LAKE, "-o", str(design))
    assert out.exit_code == 0, out.output
    store = root / "run.sqlite"
    with pytest.MonkeyPatch.context() as mp:  # a cheap stand-in reward, no MuJoCo
        from rgdsl.search import Outcome

        mp.setattr(
            "rgdsl.app.evaluator.SimEvaluator.__call__",
            lambda self, state, seed: Outcome(float(len(state.graph)) / 10.0, ""),
        )
        out = rgc(
            "search", "standard", "--algo", "random", "-n", "2", "--profile", "tiny",
            "--store", str(store),
        )  # fmt: skip
    assert out.exit_code == 0, out.output
    dot = root / "tiny.dot"
    dot.write_text(TINY_DOT)
    csv = root / "log.csv"
    out = rgc("results", str(store), "--csv", "-o", str(csv))
    assert out.exit_code == 0, out.output
    return {"design": design, "store": store, "dot": dot, "csv": csv}


@pytest.fixture
def unwritable_dir(tmp_path: Path) -> Iterator[Path]:
    """A folder in which no file can be created: a read-only folder, or (as root, who may
    write anywhere chmod allows) a system folder such as /sys."""
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        if not _can_create_in(folder):
            yield folder
            return
        for system in (Path("/sys"), Path("/proc")):
            if system.is_dir() and not _can_create_in(system):
                yield system
                return
        pytest.skip("every folder is writable here; cannot test an unwritable output path")
    finally:
        folder.chmod(0o700)
