"""A real headless Chromium, driven over the DevTools protocol, for the report's tests.

Chromium's ``--remote-debugging-pipe`` reads protocol commands from file descriptor 3 and
writes replies and events to descriptor 4, each a JSON message ending in a NUL byte; no port,
no websocket library. :func:`open_page` loads a file, records what the page logged (console
errors, uncaught exceptions, failed loads) and every URL it requested, and returns what the
tests check: those, the state of every ``<img>``, and a full-page screenshot.

As root Chromium needs ``--no-sandbox``; the background-networking flags keep it from calling
Google's servers, which a closed network refuses noisily. A fresh ``--user-data-dir`` per run
keeps one run's profile from leaking into the next.
"""

from __future__ import annotations

import base64
import dataclasses
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--remote-debugging-pipe",
)


def chromium() -> str | None:
    """The Chromium executable on PATH (Debian: ``chromium``), or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


@dataclass(frozen=True)
class PageVisit:
    """What happened when the page was opened."""

    errors: tuple[str, ...]
    #: every URL the page asked for, each cut to its first 120 characters
    requests: tuple[str, ...]
    images: tuple[dict[str, Any], ...]
    screenshot: bytes = dataclasses.field(repr=False)
    title: str = ""


class _Pipe:
    def __init__(self, write_fd: int, read_fd: int) -> None:
        self.write_fd, self.read_fd = write_fd, read_fd
        self.buffer = b""
        self.next_id = 0
        self.events: list[dict[str, Any]] = []

    def send(self, method: str, params: dict | None = None, session: str | None = None) -> int:
        self.next_id += 1
        message: dict[str, Any] = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.write_fd, json.dumps(message).encode() + b"\0")
        return self.next_id

    def _read(self, deadline: float) -> dict[str, Any]:
        while b"\0" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("Chromium did not answer in time")
            ready, _, _ = select.select([self.read_fd], [], [], left)
            if ready:
                chunk = os.read(self.read_fd, 1 << 20)
                if not chunk:
                    raise ConnectionError("Chromium closed its DevTools pipe")
                self.buffer += chunk
        raw, _, self.buffer = self.buffer.partition(b"\0")
        return json.loads(raw)

    def call(
        self, method: str, params: dict | None = None, session: str | None = None, timeout=60.0
    ) -> dict[str, Any]:
        wanted = self.send(method, params, session)
        deadline = time.monotonic() + timeout
        while True:
            message = self._read(deadline)
            if message.get("id") == wanted:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})
            if "method" in message:
                self.events.append(message)

    def wait_for(self, method: str, timeout: float = 60.0) -> dict[str, Any]:
        for event in self.events:
            if event["method"] == method:
                return event
        deadline = time.monotonic() + timeout
        while True:
            message = self._read(deadline)
            if "method" in message:
                self.events.append(message)
                if message["method"] == method:
                    return message


_IMAGES = """JSON.stringify(Array.from(document.images).map(i => ({
  complete: i.complete, width: i.naturalWidth, height: i.naturalHeight,
  scheme: i.src.split(':')[0], alt: i.alt})))"""


def _errors(events: list[dict[str, Any]]) -> list[str]:
    out = []
    for event in events:
        method, params = event["method"], event.get("params", {})
        if method == "Runtime.exceptionThrown":
            out.append(f"exception: {params['exceptionDetails'].get('text')}")
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            out.append(f"console.{params['type']}: {params.get('args')}")
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            out.append(f"log: {params['entry'].get('text')} {params['entry'].get('url', '')}")
        elif method == "Network.loadingFailed":
            out.append(f"failed load: {params.get('errorText')}")
    return out


def open_page(path: Path, *, width: int = 1100, timeout: float = 90.0) -> PageVisit:
    """Load ``path`` in a fresh headless Chromium and report what the page did."""
    executable = chromium()
    assert executable is not None, "no Chromium on PATH"
    to_child_r, to_child_w = os.pipe()
    from_child_r, from_child_w = os.pipe()

    def remap() -> None:  # in the child: the protocol's descriptors are 3 (in) and 4 (out)
        a, b = os.dup(to_child_r), os.dup(from_child_w)
        os.dup2(a, 3)
        os.dup2(b, 4)

    with tempfile.TemporaryDirectory(prefix="rgdsl-chromium-") as profile:
        process = subprocess.Popen(
            [executable, *FLAGS, f"--user-data-dir={profile}", "about:blank"],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            preexec_fn=remap,
            pass_fds=(3, 4),
        )
        os.close(to_child_r)
        os.close(from_child_w)
        pipe = _Pipe(to_child_w, from_child_r)
        try:
            targets = pipe.call("Target.getTargets", timeout=timeout)["targetInfos"]
            page = next(t for t in targets if t["type"] == "page")
            session = pipe.call(
                "Target.attachToTarget", {"targetId": page["targetId"], "flatten": True}
            )["sessionId"]
            for domain in ("Runtime", "Log", "Network", "Page"):
                pipe.call(f"{domain}.enable", session=session)
            pipe.call(
                "Emulation.setDeviceMetricsOverride",
                {"width": width, "height": 900, "deviceScaleFactor": 1, "mobile": False},
                session=session,
            )
            pipe.events.clear()  # what about:blank did is not the report's
            pipe.call("Page.navigate", {"url": path.resolve().as_uri()}, session=session)
            pipe.wait_for("Page.loadEventFired", timeout=timeout)
            images = pipe.call(
                "Runtime.evaluate", {"expression": _IMAGES, "returnByValue": True}, session=session
            )["result"]["value"]
            title = pipe.call(
                "Runtime.evaluate",
                {"expression": "document.title", "returnByValue": True},
                session=session,
            )["result"]["value"]
            shot = pipe.call(
                "Page.captureScreenshot",
                {"format": "png", "captureBeyondViewport": True},
                session=session,
                timeout=timeout,
            )["data"]
            requests = tuple(  # cut short: a data: URI is the whole picture
                e["params"]["request"]["url"][:120]
                for e in pipe.events
                if e["method"] == "Network.requestWillBeSent"
            )
            errors = tuple(_errors(pipe.events))
            try:
                pipe.call("Browser.close", timeout=10)
            except (ConnectionError, TimeoutError, RuntimeError):
                pass
        finally:
            os.close(to_child_w)
            os.close(from_child_r)
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
    return PageVisit(
        errors=errors,
        requests=requests,
        images=tuple(json.loads(images)),
        screenshot=base64.b64decode(shot),
        title=title,
    )
