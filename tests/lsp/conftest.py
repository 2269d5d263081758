"""A real ``rgc lsp`` subprocess per test module, driven over its protocol with pytest-lsp.

Each test opens its own document (a unique URI), so tests in one module share the server
without sharing state. ``debounce_ms`` is 0 so diagnostics follow each change at once; the
tests wait for the notification itself, never for a time.
"""

from __future__ import annotations

import itertools
import sys

import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

_COUNTER = itertools.count()


@pytest_lsp.fixture(
    scope="module",
    config=ClientServerConfig(server_command=[sys.executable, "-m", "rgdsl.cli.main", "lsp"]),
)
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(
        types.InitializeParams(
            capabilities=types.ClientCapabilities(),
            initialization_options={"debounce_ms": 0},
        )
    )
    yield
    await lsp_client.shutdown_session()


def new_uri(name: str = "g") -> str:
    return f"file:///tmp/rgdsl-lsp-tests/{name}_{next(_COUNTER)}.rg"


async def open_doc(client: LanguageClient, text: str, name: str = "g") -> str:
    """Open ``text`` as a new document and wait for its diagnostics."""
    uri = new_uri(name)
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="rg", version=1, text=text)
        )
    )
    await wait_diagnostics(client, uri)
    return uri


async def wait_diagnostics(client: LanguageClient, uri: str) -> list[types.Diagnostic]:
    while True:
        params = await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        if params.uri == uri:
            return list(params.diagnostics)


def position_of(text: str, needle: str, nth: int = 0, delta: int = 0) -> types.Position:
    """The position of the ``nth`` occurrence of ``needle`` (plus ``delta`` characters)."""
    at = -1
    for _ in range(nth + 1):
        at = text.index(needle, at + 1)
    at += delta
    line = text.count("\n", 0, at)
    return types.Position(line=line, character=at - (text.rfind("\n", 0, at) + 1))
