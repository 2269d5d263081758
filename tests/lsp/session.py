"""Helpers for driving the language server in tests: documents, waits, positions.

Kept out of ``conftest.py`` so tests and the fixture import one and the same module (a
conftest imported both by pytest and by name would be two modules with two counters).
"""

from __future__ import annotations

import asyncio
import itertools

from lsprotocol import types
from pytest_lsp import LanguageClient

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
