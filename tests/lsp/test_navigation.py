"""Go to definition, find references and rename, over the protocol."""

from __future__ import annotations

import re

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from rgdsl.lang.compile import compile_source
from rgdsl.resources import resolve
from tests.lsp.session import open_doc, position_of

pytestmark = pytest.mark.asyncio(loop_scope="session")

STANDARD = resolve("grammars", "standard").read_text()


def doc(uri: str) -> types.TextDocumentIdentifier:
    return types.TextDocumentIdentifier(uri=uri)


def line_col(loc: types.Location) -> tuple[int, int]:
    return loc.range.start.line, loc.range.start.character


def apply(text: str, edits: list[types.TextEdit]) -> str:
    """Apply non-overlapping edits (ASCII text) the way an editor does."""
    lines = text.split("\n")
    offsets = [0]
    for line in lines:
        offsets.append(offsets[-1] + len(line) + 1)

    def off(p: types.Position) -> int:
        return offsets[p.line] + p.character

    for e in sorted(edits, key=lambda e: off(e.range.start), reverse=True):
        text = text[: off(e.range.start)] + e.new_text + text[off(e.range.end) :]
    return text


async def test_definition_of_a_symbol_used_in_a_rule_is_its_declaration(
    client: LanguageClient,
) -> None:
    uri = await open_doc(client, STANDARD)
    pos = position_of(STANDARD, "head -> body: body_joint", delta=15)  # in make_robot
    loc = await client.text_document_definition_async(
        types.DefinitionParams(text_document=doc(uri), position=pos)
    )
    assert line_col(loc) == line_col_of(STANDARD, "edge body_joint", 5)


def line_col_of(text: str, needle: str, delta: int = 0) -> tuple[int, int]:
    p = position_of(text, needle, delta=delta)
    return p.line, p.character


async def test_definition_of_a_type_used_in_a_refinement_is_the_type(
    client: LanguageClient,
) -> None:
    uri = await open_doc(client, STANDARD)
    pos = position_of(STANDARD, "=> body_segment", delta=3)
    loc = await client.text_document_definition_async(
        types.DefinitionParams(text_document=doc(uri), position=pos)
    )
    assert line_col(loc) == line_col_of(STANDARD, "link body_segment", 5)


async def test_a_rule_local_node_and_a_type_of_the_same_name_are_told_apart(
    client: LanguageClient,
) -> None:
    uri = await open_doc(client, STANDARD)
    # `limb_mount -> limb_link: limb_joint`: the local node limb_mount of make_body_with_legs
    pos = position_of(STANDARD, "limb_mount -> limb_link")
    refs = await client.text_document_references_async(
        types.ReferenceParams(
            text_document=doc(uri),
            position=pos,
            context=types.ReferenceContext(include_declaration=True),
        )
    )
    first = line_col_of(STANDARD, "    limb_mount: limb_mount", 4)
    assert line_col(refs[0]) == first
    assert len(refs) == 3  # its node statement and two edges, never the type
    loc = await client.text_document_definition_async(
        types.DefinitionParams(text_document=doc(uri), position=pos)
    )
    assert line_col(loc) == first


async def test_references_of_a_symbol_cover_declaration_types_and_rules(
    client: LanguageClient,
) -> None:
    uri = await open_doc(client, STANDARD)
    pos = position_of(STANDARD, "node robot", delta=5)
    refs = await client.text_document_references_async(
        types.ReferenceParams(
            text_document=doc(uri),
            position=pos,
            context=types.ReferenceContext(include_declaration=False),
        )
    )
    # `start robot` and `lhs { robot: robot }` (the symbol, not the local node `robot`)
    assert sorted(line_col(r) for r in refs) == sorted(
        [line_col_of(STANDARD, "start robot", 6), line_col_of(STANDARD, "robot: robot", 7)]
    )


async def test_rename_of_a_symbol_rewrites_every_use_and_still_compiles(
    client: LanguageClient,
) -> None:
    uri = await open_doc(client, STANDARD)
    pos = position_of(STANDARD, "edge body_joint", delta=5)
    edit = await client.text_document_rename_async(
        types.RenameParams(text_document=doc(uri), position=pos, new_name="spine_joint")
    )
    new = apply(STANDARD, edit.changes[uri])
    assert not re.search(r"\bbody_joint\b", new)
    assert len(re.findall(r"\bspine_joint\b", new)) == len(re.findall(r"\bbody_joint\b", STANDARD))
    before, _ = compile_source(STANDARD)
    after, diags = compile_source(new)
    assert after is not None and not [d for d in diags if d.is_error]
    assert len(after.rules) == len(before.rules)


async def test_rename_of_a_type_rewrites_its_uses_and_its_from_bases(
    client: LanguageClient,
) -> None:
    text = STANDARD.replace(
        "link long_limb_link { length: 0.15 m, radius: 0.025 m }",
        "link long_limb_link from normal_limb_link { length: 0.15 m }",
    )
    uri = await open_doc(client, text)
    pos = position_of(text, "link normal_limb_link", delta=5)
    edit = await client.text_document_rename_async(
        types.RenameParams(text_document=doc(uri), position=pos, new_name="short_link")
    )
    new = apply(text, edit.changes[uri])
    assert not re.search(r"\bnormal_limb_link\b", new)
    assert "from short_link" in new and "=> short_link" in new
    g_old, _ = compile_source(text)
    g_new, _ = compile_source(new)
    assert g_new is not None and g_new.types[0].attrs == g_old.types[0].attrs


async def test_rename_of_a_rule_renames_it(client: LanguageClient) -> None:
    uri = await open_doc(client, STANDARD)
    pos = position_of(STANDARD, "rule end_tail", delta=6)
    edit = await client.text_document_rename_async(
        types.RenameParams(text_document=doc(uri), position=pos, new_name="finish_tail")
    )
    (change,) = edit.changes[uri]
    assert change.new_text == "finish_tail"
    g, _ = compile_source(apply(STANDARD, [change]))
    assert g is not None and g.rule_names[6] == "finish_tail"


@pytest.mark.parametrize(
    ("needle", "delta", "new_name", "reason"),
    [
        ("edge body_joint", 5, "limb_joint", "already a symbol"),
        ("edge body_joint", 5, "mount_joint", "already a joint type"),
        ("rule end_tail", 6, "end_head", "already a rule"),
        ("edge body_joint", 5, "mirrored", "not a valid name"),
        ("edge body_joint", 5, "2joint", "not a valid name"),
    ],
)
async def test_rename_is_refused_on_a_clash_or_a_bad_name(
    client: LanguageClient, needle: str, delta: int, new_name: str, reason: str
) -> None:
    uri = await open_doc(client, STANDARD)
    pos = position_of(STANDARD, needle, delta=delta)
    with pytest.raises(Exception, match=reason):
        await client.text_document_rename_async(
            types.RenameParams(text_document=doc(uri), position=pos, new_name=new_name)
        )


async def test_rename_of_a_local_node_stays_inside_its_rule(client: LanguageClient) -> None:
    uri = await open_doc(client, STANDARD)
    pos = position_of(STANDARD, "parent -> limb_link")  # append_limb_link's rhs
    edit = await client.text_document_rename_async(
        types.RenameParams(text_document=doc(uri), position=pos, new_name="above")
    )
    lines = {e.range.start.line for e in edit.changes[uri]}
    start = position_of(STANDARD, "rule append_limb_link").line
    end = position_of(STANDARD, "rule end_limb").line
    assert len(lines) == 2 and all(start < line < end for line in lines)
