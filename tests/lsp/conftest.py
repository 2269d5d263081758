"""One real ``rgc lsp`` subprocess for the whole test session, driven over its protocol with
pytest-lsp (started as ``python -m rgdsl.cli.main lsp``, the ``rgc lsp`` command).

Each test opens its own document (a unique URI), so all tests share the server without
sharing state. ``debounce_ms`` is 0 so diagnostics follow each change at once; the
tests wait for the notification itself, never for a time. Publications are counted per URI
as the client stores them (``tests.lsp.session``), so a wait can never miss one that arrived
in the same read as another.
"""

from __future__ import annotations

import sys

import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

from tests.lsp.session import published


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
