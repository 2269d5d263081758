"""rgdsl.lsp: the ``.rg`` language server (``rgc lsp``), on pygls and lsprotocol.

A top layer beside the CLI: it uses :mod:`rgdsl.lang` and :mod:`rgdsl.derive` and nothing
imports it. Modules: ``positions`` (spans ↔ LSP positions), ``index`` (where names are
declared and used), ``analysis`` (one compile of one document), ``convert`` (diagnostics),
``hover``, ``complete``, ``actions`` (quick fixes), ``rename``, ``outline``, ``describe``
(shared texts) and ``server`` (the protocol wiring). Editors' set-up: ``docs/editors.md``.
"""
