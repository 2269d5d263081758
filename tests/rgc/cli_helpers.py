"""Helpers of the command-line tests (a module of its own: conftest files cannot be imported)."""

from __future__ import annotations

from click.testing import CliRunner, Result
from rgdsl.cli.main import main

#: The original README's FrozenLake design as rule indices (original-semantics §1.11).
FROZEN_LAKE = "0,1,1,1,6,7,10,11,13,2,4,3,4,16,8,14,4,8,3,15,15,5,3,9,8"

#: A one-rule original-format grammar (the DOT importer's smallest complete input).
TINY_DOT = 'digraph seed { subgraph L { s [require_label="s"] } subgraph R { s [label="t"] } }\n'


def rgc(*args: str) -> Result:
    """Run ``rgc ARGS`` in-process as a user would (the CLI's own error handling included)."""
    return CliRunner().invoke(main, list(args), catch_exceptions=False)
