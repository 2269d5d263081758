"""Quick fixes, the outline and formatting, over the protocol."""

from __future__ import annotations

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from rgdsl.lang.compile import compile_source
from rgdsl.lang.fmt import format_text
from rgdsl.resources import resolve
from tests.lsp.session import open_doc
from tests.lsp.test_navigation import apply

pytestmark = pytest.mark.asyncio(loop_scope="session")

STANDARD = resolve("grammars", "standard").read_text()
HEADER = "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\n"


async def fixes(client: LanguageClient, text: str) -> tuple[str, list[types.CodeAction]]:
    uri = await open_doc(client, text)
    diags = list(client.diagnostics[uri])
    everything = types.Range(
        start=types.Position(line=0, character=0),
        end=types.Position(line=text.count("\n") + 1, character=0),
    )
    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            range=everything,
            context=types.CodeActionContext(diagnostics=diags),
        )
    )
    return uri, list(actions or [])


def applied(text: str, uri: str, action: types.CodeAction) -> str:
    assert action.edit is not None and action.edit.changes is not None
    return apply(text, action.edit.changes[uri])


def codes(text: str) -> list[str]:
    return [d.code for d in compile_source(text)[1]]


async def test_did_you_mean_replaces_the_misspelt_symbol(client: LanguageClient) -> None:
    text = HEADER + "rule r: s => lnik\n"
    uri, actions = await fixes(client, text)
    (fix,) = [a for a in actions if a.title == "Replace 'lnik' with 'link'"]
    assert fix.is_preferred and fix.diagnostics[0].code == "RG201"
    assert codes(applied(text, uri, fix)) == []


async def test_an_unknown_symbol_can_be_declared(client: LanguageClient) -> None:
    text = (
        HEADER + "rule r { lhs { a: s } rhs { a: s\n b: leaf\n a -> b } }\nrule f: leaf => link\n"
    )
    uri, actions = await fixes(client, text)
    (fix,) = [a for a in actions if a.title == "Add the declaration `node leaf`"]
    fixed = applied(text, uri, fix)
    assert "node s\nnode leaf\n" in fixed
    assert "RG201" not in codes(fixed)


async def test_a_missing_unit_is_offered_in_each_unit_of_the_dimension(
    client: LanguageClient,
) -> None:
    text = HEADER + "link short { length: 0.2 }\nrule r: s => short\n"
    uri, actions = await fixes(client, text)
    titles = [a.title for a in actions]
    assert titles == ["Write `0.2 m`", "Write `0.2 cm`", "Write `0.2 mm`"]
    assert codes(applied(text, uri, actions[0])) == []
    assert "length: 0.2 cm" in applied(text, uri, actions[1])


async def test_a_unit_of_the_wrong_dimension_is_replaced(client: LanguageClient) -> None:
    text = HEADER + "link short { radius: 2 deg }\nrule r: s => short\n"
    uri, actions = await fixes(client, text)
    assert [a.title for a in actions] == [
        "Use the unit `m`",
        "Use the unit `cm`",
        "Use the unit `mm`",
    ]
    assert "radius: 2 cm" in applied(text, uri, actions[1])


async def test_a_unit_on_a_plain_number_is_removed(client: LanguageClient) -> None:
    text = HEADER + "link short { friction: 0.5 m }\nrule r: s => short\n"
    uri, actions = await fixes(client, text)
    (fix,) = actions
    assert fix.title == "Remove the unit 'm'"
    fixed = applied(text, uri, fix)
    assert "friction: 0.5 }" in fixed and codes(fixed) == []


async def test_a_misspelt_attribute_and_enum_value_are_corrected(
    client: LanguageClient,
) -> None:
    text = HEADER + "terminal edge joint\njoint j { typ: fixed }\njoint k { type: hing }\n"
    _, actions = await fixes(client, text)
    titles = {a.title for a in actions}
    assert {"Replace 'typ' with 'type'", "Replace 'hing' with 'hinge'"} <= titles


async def test_a_missing_pragma_is_inserted(client: LanguageClient) -> None:
    text = HEADER.removeprefix("rg 1\n") + "rule r: s => link\n"
    uri, actions = await fixes(client, text)
    (fix,) = [a for a in actions if a.diagnostics[0].code == "RG120"]
    assert codes(applied(text, uri, fix)) == []


async def test_a_clean_file_has_no_actions(client: LanguageClient) -> None:
    _, actions = await fixes(client, STANDARD)
    assert actions == []


async def test_the_outline_lists_symbols_types_and_rules_with_their_index(
    client: LanguageClient,
) -> None:
    uri = await open_doc(client, STANDARD)
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    by_name = {s.name: s for s in symbols}
    assert by_name["standard"].kind == types.SymbolKind.Module
    assert by_name["limb_link"].detail == "node symbol"
    assert by_name["joint"].detail == "terminal edge symbol"
    assert by_name["mount_joint"].kind == types.SymbolKind.Class
    rules = [s for s in symbols if s.kind == types.SymbolKind.Function]
    assert len(rules) == 20
    assert rules[3].detail == "rule 3: body → body_segment"


async def test_formatting_gives_rgc_fmts_output(client: LanguageClient) -> None:
    messy = STANDARD.replace(
        "link body_segment { length: 0.15 m,", "link   body_segment {length:0.15 m,"
    )
    uri = await open_doc(client, messy)
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            options=types.FormattingOptions(tab_size=2, insert_spaces=True),
        )
    )
    assert apply(messy, list(edits)) == format_text(messy) == STANDARD


async def test_formatting_a_formatted_file_changes_nothing(client: LanguageClient) -> None:
    uri = await open_doc(client, STANDARD)
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            options=types.FormattingOptions(tab_size=2, insert_spaces=True),
        )
    )
    assert list(edits) == []


async def test_a_file_with_errors_is_left_alone_by_formatting(client: LanguageClient) -> None:
    uri = await open_doc(client, HEADER + "rule r: s => lnik\n")
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            options=types.FormattingOptions(tab_size=2, insert_spaces=True),
        )
    )
    assert edits is None
