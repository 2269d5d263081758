"""``rgc lsp``: the ``.rg`` language server, over stdin/stdout (see ``docs/editors.md``).

Editors start it as a subprocess and speak the Language Server Protocol to it: diagnostics as
you type (the same as ``rgc check``), hover, go to definition, references, rename,
completion, quick fixes, outline and formatting (``rgc fmt``).
"""

from __future__ import annotations

import click


@click.command("lsp")
@click.option(
    "--stdio", is_flag=True, help="Talk over stdin/stdout (the default and only transport)."
)
def lsp(stdio: bool) -> None:
    """Run the .rg language server for an editor (LSP over stdio)."""
    from rgdsl.lsp.server import main

    main()
