"""SIGKILL a child search the moment its store holds some evaluations: the crash tests' one move."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

from rgdsl.diag import StoreError
from rgdsl.store import Store


def kill_once_stored(proc: subprocess.Popen, path: Path, count: int, limit: float = 60) -> int:
    """Kill ``proc`` once the store at ``path`` holds ``count`` evaluations; the count seen.

    The child must still be running then (else it finished before it could be killed, and the
    test would prove nothing). ``limit`` seconds only bound a hung child; nothing depends on it.
    """
    seen = 0
    try:
        deadline = time.monotonic() + limit
        while time.monotonic() < deadline and proc.poll() is None:
            if path.exists():
                try:
                    with Store.open(path) as reader:
                        seen = reader.count_evaluations()
                except StoreError:  # the child may still be creating it
                    seen = 0
                if seen >= count:
                    break
            time.sleep(0.01)
        assert proc.poll() is None, "the child finished before it could be killed"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
    return seen
