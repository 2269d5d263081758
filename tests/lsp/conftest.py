"""One real ``rgc lsp`` subprocess for the whole test session, driven over its protocol with
pytest-lsp (started as ``python -m rgdsl.cli.main lsp``, the ``rgc lsp`` command).

Each test opens its own document (a unique URI), so all tests share the server without
sharing state. ``debounce_ms`` is 0 so diagnostics follow each change at once; the
tests wait for the notification itself, never for a time. Publications are counted per URI
as the client stores them (:class:`_Published`), so a wait can never miss one that arrived
in the same read as another.
"""

from __future__ import annotations

import asyncio
import itertools
import sys

import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

_COUNTER = itertools.count()


class _Published(dict):
    """The client's ``diagnostics`` table, counting publications and waking waiters."""

    def __init__(self, *args: object) -> None:
        super().__init__(*args)
        self.counts: dict[str, int] = {}
        self.waiters: list[asyncio.Future[None]] = []

    def __setitem__(self, uri: str, diagnostics: object) -> None:
        super().__setitem__(uri, diagnostics)
        self.counts[uri] = self.counts.get(uri, 0) + 1
        for w in self.waiters:
            if not w.done():
                w.set_result(None)
        self.waiters.clear()

    async def changed(self) -> None:
        fut: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        self.waiters.append(fut)
        await fut


def published(client: LanguageClient) -> _Published:
    if not isinstance(client.diagnostics, _Published):
        client.diagnostics = _Published(client.diagnostics)
    return client.diagnostics


@pytest_lsp.fixture(
    scope="session",
    config=ClientServerConfig(server_command=[sys.executable, "-m", "rgdsl.cli.main", "lsp"]),
)
async def client(lsp_client: LanguageClient):
    published(lsp_client)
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
    before = published(client).counts.get(uri, 0)
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="rg", version=1, text=text)
        )
    )
    await wait_diagnostics(client, uri, before)
    return uri


def mark(client: LanguageClient, uri: str) -> int:
    """How many times ``uri``'s diagnostics were published so far (for :func:`wait_diagnostics`)."""
    return published(client).counts.get(uri, 0)


async def wait_diagnostics(client: LanguageClient, uri: str, after: int) -> list[types.Diagnostic]:
    """The diagnostics of the first publication for ``uri`` after the ``after``-th."""
    table = published(client)
    while table.counts.get(uri, 0) <= after:
        await table.changed()
    return list(table[uri])


def position_of(text: str, needle: str, nth: int = 0, delta: int = 0) -> types.Position:
    """The position of the ``nth`` occurrence of ``needle`` (plus ``delta`` characters)."""
    at = -1
    for _ in range(nth + 1):
        at = text.index(needle, at + 1)
    at += delta
    line = text.count("\n", 0, at)
    return types.Position(line=line, character=at - (text.rfind("\n", 0, at) + 1))
