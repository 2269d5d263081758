"""``rgc lsp`` and ``rgc explain`` are registered commands of the ``rgc`` group."""

from __future__ import annotations

from click.testing import CliRunner
from rgdsl.cli.main import main


def test_rgc_lists_the_language_server_and_explain() -> None:
    result = CliRunner().invoke(main, ["--help"])
    assert result.exit_code == 0
    assert "lsp" in result.output and "explain" in result.output


def test_rgc_lsp_help_says_it_speaks_lsp_over_stdio() -> None:
    result = CliRunner().invoke(main, ["lsp", "--help"])
    assert result.exit_code == 0
    assert "language server" in result.output and "stdio" in result.output
