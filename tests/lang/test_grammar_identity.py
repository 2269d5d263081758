"""What the grammar's content hash covers (docs/language.md, "Grammar identity")."""

from __future__ import annotations

from rgdsl.lang.compile import compile_source

BASE = "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\nrule r: s => link\n"


def _hash(text: str) -> str:
    grammar, diags = compile_source(text, path="g.rg")
    assert grammar is not None, diags
    return grammar.content_hash


def test_an_unused_declaration_is_part_of_the_identity() -> None:
    with_unused = BASE.replace("node s\n", "node s, spare\n")
    assert _hash(with_unused) != _hash(BASE)


def test_comments_whitespace_and_declaration_order_are_not() -> None:
    reordered = "rg 1\ngrammar g\nstart s\nterminal node link\n# a comment\nnode   s\n"
    assert _hash(reordered + "rule r: s => link\n") == _hash(BASE)
