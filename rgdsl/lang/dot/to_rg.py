"""A DOT-imported grammar printed as ``.rg`` source, checked before anyone sees it.

The printer is a second implementation of the language's meaning (the compiler is the first),
so the text it makes is compiled again and must give the imported grammar back: a printer bug
then fails loudly instead of silently changing someone's grammar (``rgc fmt`` has the same net,
:mod:`rgdsl.lang.fmt`). It costs one compile of a few kilobytes.
"""

from __future__ import annotations

from rgdsl.derive.grammar import Grammar
from rgdsl.diag import GrammarError
from rgdsl.lang.compile import compile_source
from rgdsl.lang.dot.importer import printed_size_error
from rgdsl.lang.printer import grammar_to_rg

__all__ = ["dot_grammar_to_rg"]


def dot_grammar_to_rg(grammar: Grammar, dot_path: str) -> str:
    """The ``.rg`` source of ``grammar``, imported from ``dot_path``.

    Raises :class:`GrammarError` (its diagnostics attached) when the text would exceed the
    ``.rg`` size limit (RG168) or would not compile back to ``grammar``.
    """
    name = dot_path.replace("\\", "/").rsplit("/", 1)[-1]
    source = grammar_to_rg(
        grammar,
        comment=f"Imported from {name} (original RoboGrammar DOT) by rgc import-dot.\n"
        "rN: the rule's index in the original's rule sequences.",
        rule_indices=True,
    )
    too_large = printed_size_error(source, dot_path)
    if too_large is not None:
        raise GrammarError(str(too_large), [too_large])
    again, diagnostics = compile_source(source, path=f"<.rg printed from {dot_path}>")
    if again != grammar:
        raise GrammarError(
            f"{dot_path}: internal error: the printed .rg source does not compile back to the "
            "imported grammar; nothing written. Please report this with the DOT file.",
            list(diagnostics),
        )
    return source
