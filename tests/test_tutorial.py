"""docs/tutorial.md: its grammar is the shipped example file, and every command in it runs."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.lang import check_file

REPO = Path(__file__).resolve().parents[1]
TUTORIAL = REPO / "docs" / "tutorial.md"
GRAMMAR = REPO / "docs" / "tutorial" / "crawler.rg"


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"^```{lang}\n(.*?)^```", TUTORIAL.read_text(), re.M | re.S)


def _commands() -> list[str]:
    lines = [line.strip() for block in _blocks("bash") for line in block.splitlines()]
    return [line for line in lines if line and not line.startswith("#")]


def _lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.strip()]


def test_the_grammar_in_the_text_is_the_example_file() -> None:
    assert _lines("\n".join(_blocks("rg"))) == _lines(GRAMMAR.read_text())


def test_the_example_grammar_checks_without_any_diagnostic() -> None:
    assert check_file(GRAMMAR) == []


def test_every_picture_it_shows_exists() -> None:
    pictures = re.findall(r"!\[[^]]*\]\((img/[^)]+)\)", TUTORIAL.read_text())
    assert len(pictures) == 5
    for picture in pictures:
        assert (REPO / "docs" / picture).is_file(), picture


def test_every_command_is_an_rgc_command_that_exists() -> None:
    commands = _commands()
    assert len(commands) >= 10
    for command in commands:
        words = command.split()
        assert words[0] == "rgc", command
        if len(words) > 1 and not words[1].startswith("-"):
            assert CliRunner().invoke(main, [words[1], "--help"]).exit_code == 0, command


def _gl() -> str:
    from rgdsl.mjcf.render import GL_BACKENDS, _probe

    for backend in GL_BACKENDS:
        if _probe(backend):
            return backend
    pytest.skip("no offscreen OpenGL backend (install libegl1 libgl1-mesa-dri or libosmesa6)")


def _env() -> dict[str, str]:
    bin_dir = str(Path(sys.executable).parent)  # where the rgc script of this install is
    return {**os.environ, "MUJOCO_GL": _gl(), "PATH": bin_dir + os.pathsep + os.environ["PATH"]}


@pytest.mark.slow
def test_every_command_runs_in_order(tmp_path: Path) -> None:
    shutil.copy(GRAMMAR, tmp_path / "crawler.rg")
    env = _env()
    for command in _commands():
        done = subprocess.run(
            ["bash", "-c", command], cwd=tmp_path, env=env, capture_output=True, text=True
        )
        assert done.returncode == 0, f"{command}\n{done.stdout}\n{done.stderr}"
    assert (tmp_path / "best.gif").is_file() and (tmp_path / "hexapod.png").is_file()


@pytest.mark.slow
def test_the_pictures_script_renders_every_picture(tmp_path: Path) -> None:
    script = REPO / "docs" / "tutorial" / "pictures.sh"
    done = subprocess.run(
        ["bash", str(script), str(tmp_path)], cwd=REPO, env=_env(), capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    made = sorted(p.name for p in tmp_path.iterdir())
    shown = sorted(
        Path(p).name for p in re.findall(r"\((img/tutorial-[^)]+)\)", TUTORIAL.read_text())
    )
    assert made == shown
