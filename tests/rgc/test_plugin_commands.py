"""Commands from plug-in packages (entry-point group ``rgdsl.commands``) in ``rgc``.

A throw-away distribution on sys.path registers the commands, as ``pip install`` would.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner
from plugin_dist import install
from rgdsl.cli.main import main

COMMANDS = """
import click

@click.command("hello")
@click.option("--name", default="world", help="Whom to greet.")
def hello(name):
    '''Greet NAME from a plug-in package.'''
    click.echo(f"hello, {name}")
"""

BROKEN = """
raise ImportError("this plug-in needs a package that is not installed")
"""


@pytest.fixture
def plugin_commands(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    install(
        tmp_path,
        monkeypatch,
        {
            "rgdsl.commands": {
                "hello": "rgdsl_test_commands:hello",
                "broken": "rgdsl_test_broken:command",
            }
        },
        {"rgdsl_test_commands": COMMANDS, "rgdsl_test_broken": BROKEN},
    )


def test_a_plugin_command_runs_like_a_builtin(plugin_commands: None) -> None:
    result = CliRunner().invoke(main, ["hello", "--name", "robots"])
    assert result.exit_code == 0, result.output
    assert result.stdout == "hello, robots\n"


def test_a_plugin_command_has_its_own_help(plugin_commands: None) -> None:
    result = CliRunner().invoke(main, ["hello", "--help"])
    assert result.exit_code == 0
    assert "Greet NAME from a plug-in package." in result.stdout and "--name" in result.stdout


def test_top_level_help_lists_plugin_commands_and_survives_a_broken_one(
    plugin_commands: None,
) -> None:
    result = CliRunner().invoke(main, ["--help"])
    assert result.exit_code == 0
    listed = [line.split()[0] for line in result.stdout.split("Commands:")[1].splitlines() if line]
    assert "hello" in listed and "check" in listed and "search" in listed
    assert "broken" not in listed
    assert "Greet NAME from a plug-in package." in result.stdout
    # the broken plug-in is named once, with the reason and the fix, and no traceback
    assert result.stderr.count("the command 'broken' (rgdsl_test_broken:command)") == 1
    assert "ImportError: this plug-in needs a package that is not installed" in result.stderr
    assert "reinstall the package that provides it" in result.stderr
    assert "Traceback" not in result.output


def test_running_a_broken_plugin_command_is_a_clear_error(plugin_commands: None) -> None:
    result = CliRunner().invoke(main, ["broken"])
    assert result.exit_code == 2  # click's usage error: there is no such working command
    assert "could not be loaded (ImportError: this plug-in needs a package" in result.stderr
    assert "Traceback" not in result.output
