"""``python -m rgdsl.lsp``: the language server over stdio (the same as ``rgc lsp``)."""

from rgdsl.lsp.server import main

main()
