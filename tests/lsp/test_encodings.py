"""Positions in the encoding the client asks for: UTF-16 by default, UTF-8 for Helix."""

from __future__ import annotations

import sys

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

from tests.lsp.session import open_doc, published

pytestmark = pytest.mark.asyncio(loop_scope="session")

# one astral character where a name belongs: RG101 covers exactly it
TEXT = "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\nrule r: s => link\nnode \U0001f600\n"


@pytest_lsp.fixture(
    scope="session",
    config=ClientServerConfig(server_command=[sys.executable, "-m", "rgdsl.lsp"]),
)
async def utf8_client(lsp_client: LanguageClient):
    published(lsp_client)
    await lsp_client.initialize_session(
        types.InitializeParams(
            capabilities=types.ClientCapabilities(
                general=types.GeneralClientCapabilities(
                    position_encodings=[types.PositionEncodingKind.Utf8]
                )
            ),
            initialization_options={"debounce_ms": 0},
        )
    )
    yield
    await lsp_client.shutdown_session()


def width(d: types.Diagnostic) -> int:
    assert d.range.start.line == d.range.end.line == 6
    return d.range.end.character - d.range.start.character


async def test_utf16_counts_an_astral_character_as_two_units(client: LanguageClient) -> None:
    uri = await open_doc(client, TEXT)
    (d,) = client.diagnostics[uri]
    assert d.code == "RG101" and d.range.start.character == 5 and width(d) == 2


async def test_utf8_counts_its_bytes(utf8_client: LanguageClient) -> None:
    uri = await open_doc(utf8_client, TEXT)
    (d,) = utf8_client.diagnostics[uri]
    assert d.code == "RG101" and d.range.start.character == 5 and width(d) == 4
