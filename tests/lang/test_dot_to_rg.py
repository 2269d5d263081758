"""A DOT-imported grammar becomes .rg text only if that text compiles back to the grammar."""

from __future__ import annotations

import pytest
from shared_data import ORIGINALS, require

from rgdsl.diag import GrammarError
from rgdsl.lang import compile_source
from rgdsl.lang.dot import load_dot, to_rg
from rgdsl.lang.dot.to_rg import dot_grammar_to_rg


@pytest.fixture
def apr30():
    return load_dot(require(ORIGINALS / "grammar_apr30.dot"), name="standard")


def test_the_printed_source_compiles_back_to_the_imported_grammar(apr30):
    source = dot_grammar_to_rg(apr30, "grammar_apr30.dot")
    again, _ = compile_source(source, path="printed.rg")
    assert again == apr30


def test_the_printed_source_names_the_dot_file_it_came_from(apr30):
    source = dot_grammar_to_rg(apr30, "some/dir/grammar_apr30.dot")
    assert "Imported from grammar_apr30.dot" in source


def test_a_printer_that_loses_a_rule_is_refused_not_written(apr30, monkeypatch):
    real = to_rg.grammar_to_rg

    def drops_the_last_rule(grammar, **kwargs):
        text = real(grammar, **kwargs)
        last = grammar.rules[-1].name
        return text[: text.index(f"rule {last}")]

    monkeypatch.setattr(to_rg, "grammar_to_rg", drops_the_last_rule)
    with pytest.raises(GrammarError, match="does not compile back to the imported grammar"):
        dot_grammar_to_rg(apr30, "grammar_apr30.dot")
