"""Property tests: mutated grammars and random bytes give diagnostics or a grammar, never a crash.

Mutations work on tokens of the shipped grammars (delete, duplicate, swap, replace with another
token or random text), so most inputs are *almost* valid — the hard case for error recovery.
Example counts are kept small so the default run stays fast.
"""

from __future__ import annotations

import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rgdsl.derive.grammar import Grammar
from rgdsl.diag import Diagnostic, Severity
from rgdsl.lang.compile import compile_bytes, compile_source

GRAMMARS = Path(__file__).resolve().parents[2] / "grammars"
CASES = Path(__file__).parent / "cases"
SOURCES = [p.read_text() for p in sorted(GRAMMARS.glob("*.rg"))] + [
    p.read_text() for p in sorted((CASES / "valid").glob("*.rg"))
]
TOKEN = re.compile(r"\s+|[A-Za-z_]\w*|-?[0-9.]+(?:e-?\d+)?|->|=>|\S")
SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def tokens(text: str) -> list[str]:
    return TOKEN.findall(text)


def assert_well_formed(grammar: Grammar | None, diags: list[Diagnostic]) -> None:
    assert all(isinstance(d, Diagnostic) for d in diags)
    if grammar is None:
        assert any(d.severity is Severity.ERROR for d in diags)
    else:
        assert not any(d.is_error for d in diags)
        _ = grammar.content_hash
    for d in diags:
        assert d.code.startswith("RG") and d.message
        if d.span is not None:
            assert d.span.line >= 1 and d.span.column >= 1


@st.composite
def mutated(draw: st.DrawFn) -> str:
    toks = tokens(draw(st.sampled_from(SOURCES)))
    for _ in range(draw(st.integers(1, 4))):
        if not toks:
            break
        i = draw(st.integers(0, len(toks) - 1))
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "replace", "insert"]))
        if op == "delete":
            del toks[i]
        elif op == "duplicate":
            toks.insert(i, toks[i])
        elif op == "swap" and i + 1 < len(toks):
            toks[i], toks[i + 1] = toks[i + 1], toks[i]
        elif op == "replace":
            toks[i] = draw(st.sampled_from(toks))
        else:
            toks.insert(i, draw(st.text(max_size=3)))
    return "".join(toks)


@SETTINGS
@given(mutated())
def test_mutated_grammar_gives_a_grammar_or_errors(text: str) -> None:
    assert_well_formed(*compile_source(text, path="mutant.rg"))


@SETTINGS
@given(st.binary(max_size=300))
def test_random_bytes_never_crash(data: bytes) -> None:
    assert_well_formed(*compile_bytes(data, path="junk.rg"))


@SETTINGS
@given(st.sampled_from(SOURCES), st.integers(min_value=0))
def test_truncated_grammar_never_crashes(text: str, cut: int) -> None:
    assert_well_formed(*compile_source(text[: cut % (len(text) + 1)], path="cut.rg"))


@SETTINGS
@given(st.text(alphabet="rgulenodk{}[]:,->=# \n0123456789.", max_size=200))
def test_token_soup_never_crashes(text: str) -> None:
    assert_well_formed(*compile_source(text, path="soup.rg"))


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_any_compiling_mutant_formats_safely(text: str) -> None:
    from rgdsl.lang.fmt import FormatterError, format_text

    grammar, _ = compile_source(text, path="mutant.rg")
    if grammar is None:
        return
    try:
        out = format_text(text, path="mutant.rg")
    except FormatterError as err:  # the formatter's own safety net tripped: a bug
        raise AssertionError(str(err)) from err
    assert compile_source(out)[0].content_hash == grammar.content_hash
