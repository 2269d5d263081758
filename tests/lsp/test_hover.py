"""Hover over the protocol: symbols, component types, rules, local names, attributes."""

from __future__ import annotations

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from rgdsl.resources import resolve
from tests.lsp.session import open_doc, position_of

pytestmark = pytest.mark.asyncio(loop_scope="session")

STANDARD = resolve("grammars", "standard").read_text()


async def hover(client: LanguageClient, text: str, needle: str, delta: int = 0) -> str:
    uri = await open_doc(client, text)
    result = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            position=position_of(text, needle, delta=delta),
        )
    )
    assert result is not None
    assert isinstance(result.contents, types.MarkupContent)
    return result.contents.value


async def test_a_symbol_shows_its_kind_and_the_rules_that_produce_and_consume_it(
    client: LanguageClient,
) -> None:
    text = await hover(client, STANDARD, "node robot, head, body", delta=12)  # `head`
    assert "nonterminal node symbol" in text
    assert "produced by: `make_robot` (0)" in text
    assert "consumed by: `end_head` (7)" in text


async def test_a_terminal_symbol_lists_its_types(client: LanguageClient) -> None:
    text = await hover(client, STANDARD, "terminal node link", delta=14)
    assert "terminal node symbol" in text
    assert "`body_segment`" in text and "`long_limb_link`" in text


async def test_a_type_shows_every_attribute_through_its_from_chain_with_units(
    client: LanguageClient,
) -> None:
    source = STANDARD.replace(
        "link long_limb_link { length: 0.15 m, radius: 0.025 m }",
        "link long_limb_link from normal_limb_link { length: 15 cm, density: 2 kg/m }",
    )
    text = await hover(client, source, "link long_limb_link", delta=6)
    assert "**link type** `long_limb_link`: symbol `link`, from `normal_limb_link`" in text
    assert "| `length` | 0.15 m | set here |" in text
    assert "| `radius` | 0.025 m | from normal_limb_link |" in text
    assert "| `friction` | 0.9 | default |" in text
    assert "mass: 0.3 kg" in text


async def test_a_joint_type_shows_its_rotation_in_degrees(client: LanguageClient) -> None:
    text = await hover(client, STANDARD, "joint mount_joint", delta=7)
    assert "| `rotation` | 90 deg about [0, 1, 0] | set here |" in text
    assert "| `torque` | 1 N*m | default |" in text


async def test_a_rule_shows_both_sides_its_index_and_the_designs_that_need_it(
    client: LanguageClient,
) -> None:
    text = await hover(client, STANDARD, "rule make_body_without_legs", delta=6)
    assert "index 3" in text
    assert "`body → body_segment`" in text
    # every complete design of the standard grammar has a legless body segment... or not:
    # the count is the total minus the count of the grammar without the rule
    assert "designs needing it within 40 steps:" in text
    assert "of 300239975158033" in text


async def test_a_rule_block_shows_its_statements_on_one_line(client: LanguageClient) -> None:
    text = await hover(client, STANDARD, "rule make_robot", delta=6)
    assert "needing it within 40 steps: 300239975158033 of 300239975158033" in text  # all
    assert (
        "`robot: robot → head: head; body: body; tail: tail; head -> body: body_joint; "
        "body -> tail: body_joint`"
    ) in text


async def test_a_local_node_says_whether_the_rule_keeps_it(client: LanguageClient) -> None:
    text = await hover(client, STANDARD, "rhs { parent }", delta=6)  # end_limb
    assert text.startswith("**node** `parent` of rule `end_limb`")
    assert "kept" in text
    text = await hover(
        client, STANDARD, "    limb: limb\n    parent -> limb\n  }\n  rhs { parent }", delta=4
    )
    assert "deleted" in text and "matches `limb`" in text


async def test_hover_over_an_attribute_names_its_type_and_units(client: LanguageClient) -> None:
    text = await hover(client, STANDARD, "density: 3 kg/m")
    assert text.startswith("**attribute** `density`: a mass per length (kg/m, g/m)")


async def test_a_rule_of_a_large_grammar_says_why_it_is_not_counted(
    client: LanguageClient,
) -> None:
    rules = "".join(f"rule r{i}: s => link\n" for i in range(101))
    source = "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\n" + rules
    text = await hover(client, source, "rule r7", delta=5)
    assert "not counted: the grammar has 101 rules" in text
