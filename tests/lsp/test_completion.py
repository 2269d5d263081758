"""Completion over the protocol: keywords from the parser, names, attributes and values."""

from __future__ import annotations

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from rgdsl.resources import resolve
from tests.lsp.session import new_uri, open_doc

pytestmark = pytest.mark.asyncio(loop_scope="session")

STANDARD = resolve("grammars", "standard").read_text()
CURSOR = "‸"


async def labels(client: LanguageClient, text_with_cursor: str) -> list[str]:
    """Labels offered at the cursor mark of a document (opened without the mark)."""
    at = text_with_cursor.index(CURSOR)
    text = text_with_cursor.replace(CURSOR, "")
    uri = await open_doc(client, text)
    line = text.count("\n", 0, at)
    char = at - (text.rfind("\n", 0, at) + 1)
    result = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            position=types.Position(line=line, character=char),
        )
    )
    assert isinstance(result, types.CompletionList)
    return [item.label for item in result.items]


def _at_end(extra: str) -> str:
    return STANDARD + extra


async def test_between_statements_the_statement_keywords_are_offered(
    client: LanguageClient,
) -> None:
    got = await labels(client, _at_end("\n" + CURSOR))
    assert {"rule", "node", "edge", "terminal", "link", "joint", "start"} <= set(got)
    assert "lhs" not in got and "mirrored" not in got


async def test_after_an_edge_type_the_parser_offers_mirrored_and_as(
    client: LanguageClient,
) -> None:
    got = await labels(
        client,
        _at_end(
            "\nrule r {\n  lhs { a: body }\n  rhs { a: body\n b: limb\n a -> b: mount_joint "
            + CURSOR
        ),
    )
    assert {"mirrored", "as"} <= set(got)


async def test_inside_a_rule_only_lhs_comes_first(client: LanguageClient) -> None:
    assert await labels(client, _at_end("\nrule r {\n  " + CURSOR)) == ["lhs"]


async def test_a_link_type_block_offers_the_link_attributes_not_yet_given(
    client: LanguageClient,
) -> None:
    got = await labels(client, _at_end("\nlink short { length: 0.1 m, " + CURSOR))
    assert "radius" in got and "density" in got and "shape" in got
    assert "length" not in got and "axis" not in got


async def test_a_joint_type_block_offers_the_joint_attributes(client: LanguageClient) -> None:
    got = await labels(client, _at_end("\njoint j { " + CURSOR))
    assert {"type", "axis", "rotation", "limits", "torque"} <= set(got)
    assert "mirror" not in got and "radius" not in got


async def test_an_enum_attribute_offers_its_values(client: LanguageClient) -> None:
    assert await labels(client, _at_end("\njoint j { type: " + CURSOR)) == [
        "hinge",
        "fixed",
        "free",
    ]


async def test_after_a_number_the_units_of_the_attributes_dimension_are_offered(
    client: LanguageClient,
) -> None:
    assert await labels(client, _at_end("\nlink l { radius: 0.02 " + CURSOR)) == ["m", "cm", "mm"]
    assert await labels(client, _at_end("\njoint j { torque: 2 " + CURSOR)) == ["N*m", "Nm"]


async def test_a_dimensional_value_is_offered_with_its_units(client: LanguageClient) -> None:
    got = await labels(client, _at_end("\nlink l { density: " + CURSOR))
    assert got == ["1 kg/m", "1 g/m"]


async def test_a_right_hand_edge_label_offers_edge_symbols_and_joint_types(
    client: LanguageClient,
) -> None:
    got = await labels(
        client,
        _at_end("\nrule r {\n  lhs { a: body }\n  rhs { a: body\n b: limb\n a -> b: " + CURSOR),
    )
    assert "body_joint" in got and "mount_joint" in got and "joint" in got
    assert "body" not in got and "body_segment" not in got


async def test_a_left_hand_node_offers_node_symbols_only(client: LanguageClient) -> None:
    got = await labels(client, _at_end("\nrule r {\n  lhs { a: " + CURSOR))
    assert "body" in got and "link" in got
    assert "body_segment" not in got and "body_joint" not in got


async def test_after_an_arrow_the_rules_node_names_are_offered(client: LanguageClient) -> None:
    got = await labels(
        client, _at_end("\nrule r {\n  lhs { top: body\n low: limb\n top -> " + CURSOR + "low }")
    )
    assert got == ["top", "low"]


async def test_after_start_the_nonterminal_node_symbols_are_offered(
    client: LanguageClient,
) -> None:
    text = STANDARD.replace("start robot", "start " + CURSOR)
    got = await labels(client, text)
    assert set(got) == {"robot", "head", "body", "tail", "limb", "limb_link"}


async def test_from_offers_types_of_the_same_kind(client: LanguageClient) -> None:
    got = await labels(client, _at_end("\nlink l from " + CURSOR))
    assert "body_segment" in got and "mount_joint" not in got


async def test_names_still_complete_while_the_file_does_not_parse(
    client: LanguageClient,
) -> None:
    # the first version parses; the edit leaves an unfinished statement
    uri = await open_doc(client, STANDARD)
    broken = STANDARD + "\nrule r: limb_link => "
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=broken)],
        )
    )
    lines = broken.split("\n")
    result = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            position=types.Position(line=len(lines) - 1, character=len(lines[-1])),
        )
    )
    got = [i.label for i in result.items]
    assert "normal_limb_link" in got and "limb_link" in got
    assert "mount_joint" not in got
    assert new_uri()  # documents are independent
