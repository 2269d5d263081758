"""``rgc --help`` lists every command without importing one, and every command has help."""

from __future__ import annotations

import subprocess
import sys

import click
import pytest
from click.testing import CliRunner
from rgdsl.cli.main import COMMANDS, SHORT_HELP, main

LISTED_MODULES = """
import sys
from rgdsl.cli.main import main
try:
    main(["--help"])
except SystemExit:
    pass
print(sorted(m for m in sys.modules if m.startswith("rgdsl.cli.cmd_")))
print("mujoco" in sys.modules, "torch" in sys.modules)
"""


def test_top_level_help_imports_no_command_module() -> None:
    out = subprocess.run(
        [sys.executable, "-c", LISTED_MODULES], capture_output=True, text=True, check=True
    ).stdout.splitlines()
    assert out[-2] == "[]"
    assert out[-1] == "False False"


def test_top_level_help_lists_every_command_with_its_own_help() -> None:
    result = CliRunner().invoke(main, ["--help"])
    assert result.exit_code == 0
    for name in COMMANDS:
        assert name in result.output
    assert "Explain a diagnostic CODE" in result.output


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_the_listed_help_is_the_command_s_own(name: str) -> None:
    command = main.get_command(click.Context(main), name)
    assert command is not None
    assert SHORT_HELP[name] == (command.short_help or command.get_short_help_str(limit=80))


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_command_has_help(name: str) -> None:
    result = CliRunner().invoke(main, [name, "--help"])
    assert result.exit_code == 0, result.output
    assert result.output.startswith(f"Usage: main {name} [OPTIONS]"), result.output
    command = main.get_command(click.Context(main), name)
    described = " ".join((command.help or "").split("\n\n")[0].split())
    shown = " ".join(result.output.split())  # click rewraps the text to the terminal
    assert described and described in shown  # its own description, not another's
    assert "Options:" in result.output and "-h, --help" in result.output
