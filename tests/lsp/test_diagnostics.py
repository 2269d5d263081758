"""Diagnostics over the protocol: the same codes, ranges and related places as ``rgc check``."""

from __future__ import annotations

from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from rgdsl.lang.compile import compile_source
from rgdsl.resources import resolve
from tests.lsp.session import mark, open_doc, wait_diagnostics

pytestmark = pytest.mark.asyncio(loop_scope="session")

GOOD = """rg 1
grammar g
start s
node s
terminal node link
rule r: s => link
"""

TYPO = GOOD.replace("rule r: s => link", "rule r: s => lnk")


async def test_a_clean_file_has_no_diagnostics(client: LanguageClient) -> None:
    uri = await open_doc(client, GOOD)
    assert list(client.diagnostics[uri]) == []


async def test_an_unknown_name_is_reported_at_the_name_with_its_code(
    client: LanguageClient,
) -> None:
    uri = await open_doc(client, TYPO)
    (d,) = list(client.diagnostics[uri])
    assert d.code == "RG201" and d.source == "rgc"
    assert d.severity == types.DiagnosticSeverity.Error
    assert (d.range.start.line, d.range.start.character) == (5, 13)
    assert (d.range.end.line, d.range.end.character) == (5, 16)
    assert "did you mean 'link'?" in d.message


async def test_every_change_is_rechecked(client: LanguageClient) -> None:
    uri = await open_doc(client, GOOD)
    before = mark(client, uri)
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[
                types.TextDocumentContentChangePartial(
                    range=types.Range(
                        start=types.Position(line=5, character=13),
                        end=types.Position(line=5, character=17),
                    ),
                    text="lnk",
                )
            ],
        )
    )
    diags = await wait_diagnostics(client, uri, before)
    assert [d.code for d in diags] == ["RG201"]


async def test_a_syntax_error_is_reported_like_rgc_check(client: LanguageClient) -> None:
    text = GOOD.replace("rule r: s => link", "rule r { lhs { s: s } rhs { s: link }")
    uri = await open_doc(client, text)
    _, expected = compile_source(text, path="x.rg")
    assert [d.code for d in list(client.diagnostics[uri])] == [d.code for d in expected]
    assert [d.range.start.line + 1 for d in list(client.diagnostics[uri])] == [
        d.span.line for d in expected if d.span
    ]


async def test_a_second_declaration_points_at_the_first(client: LanguageClient) -> None:
    uri = await open_doc(client, GOOD.replace("node s\n", "node s\nnode s\n"))
    (d,) = [d for d in list(client.diagnostics[uri]) if d.code == "RG207"]
    assert d.range.start.line == 4
    (related,) = d.related_information
    assert related.location.uri == uri and related.location.range.start.line == 3


async def test_the_standard_grammar_gets_exactly_rgc_checks_diagnostics(
    client: LanguageClient,
) -> None:
    text = resolve("grammars", "standard").read_text()
    text = text.replace("max_steps 40", "max_steps 40\nnode unused_symbol")
    uri = await open_doc(client, text)
    _, expected = compile_source(text, path="standard.rg")
    got = [
        (d.code, d.range.start.line + 1, d.range.start.character + 1)
        for d in client.diagnostics[uri]
    ]
    assert got == [(d.code, d.span.line, d.span.column) for d in expected if d.span]
    assert got and got[0][0] == "RG325"


async def test_the_last_of_several_quick_edits_is_what_gets_reported(
    client: LanguageClient,
) -> None:
    uri = await open_doc(client, GOOD)
    before = mark(client, uri)
    for version, text in ((2, TYPO), (3, GOOD.replace("node s\n", "node s\nnode unused\n"))):
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
                content_changes=[types.TextDocumentContentChangeWholeDocument(text=text)],
            )
        )
    # version 2 may or may not be published (a compile may start before version 3 arrives);
    # version 3 is, and last
    diags = await wait_diagnostics(client, uri, before)
    if [d.code for d in diags] == ["RG201"]:
        diags = await wait_diagnostics(client, uri, before + 1)
    assert [d.code for d in diags] == ["RG325"]


async def test_closing_a_document_clears_its_diagnostics(client: LanguageClient) -> None:
    uri = await open_doc(client, TYPO)
    before = mark(client, uri)
    client.text_document_did_close(
        types.DidCloseTextDocumentParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    assert await wait_diagnostics(client, uri, before) == []


async def test_the_code_links_to_its_explain_page(client: LanguageClient) -> None:
    uri = await open_doc(client, TYPO)
    (d,) = client.diagnostics[uri]
    href = d.code_description.href
    assert href.startswith("file://") and href.endswith("/RG201.md")
    assert Path(unquote(urlparse(href).path)).read_text().startswith("# RG201: ")
