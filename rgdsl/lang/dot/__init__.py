"""rgdsl.lang.dot: the importer of the original RoboGrammar's DOT grammar files.

A front end of its own beside the ``.rg`` one, sharing only its value ranges and identifier
rules, so the original's dialect never leaks into the ``.rg`` language. Stages, imported in one
direction: ``lex`` (tokens with positions) ← ``values`` (attribute forms and ranges) ←
``parse`` (digraphs) ← ``build`` (digraph → :class:`~rgdsl.derive.rule.Rule`) ← ``importer``
(the pipeline, the grammar, and the diagnostics table RG150-RG169).
"""

from __future__ import annotations

from rgdsl.lang.dot.importer import (
    DEFAULT_MAX_STEPS,
    MAX_DOT_BYTES,
    MAX_DOT_DEPTH,
    MAX_DOT_EDGES,
    decode_dot,
    dot_to_grammar,
    import_dot,
    load_dot,
    printed_size_error,
    read_dot,
)

__all__ = [
    "DEFAULT_MAX_STEPS",
    "MAX_DOT_BYTES",
    "MAX_DOT_DEPTH",
    "MAX_DOT_EDGES",
    "decode_dot",
    "dot_to_grammar",
    "import_dot",
    "load_dot",
    "printed_size_error",
    "read_dot",
]
