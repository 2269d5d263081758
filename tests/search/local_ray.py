"""A real two-node Ray cluster on this machine, for the tests: a head and one worker node.

Each ``ray start`` runs in a process group of its own (``start_new_session``), and every Ray
process it starts (GCS, raylet, agents, the workers the raylet forks) stays in that group. So
the cluster is stopped by signalling exactly those two groups, never with ``ray stop`` (which
stops every Ray process on the machine, other people's included), and the worker node can be
"lost" mid-search by SIGKILLing its group.

The nodes talk over loopback, at 127.0.0.2: Ray replaces the literal 127.0.0.1 (and
"localhost") by the machine's routable address, while any other loopback address is taken as
given. Every port Ray would otherwise fix (dashboard 8265, agents 52365...) is a free one, so
two clusters, or somebody else's Ray, can run on the machine at once. (Ray's servers listen on
every interface whatever the node address; the cluster's own traffic stays on loopback.)
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["LocalCluster", "free_ports"]

_RAY = str(Path(sys.executable).with_name("ray"))


def free_ports(n: int) -> list[int]:
    """``n`` distinct TCP ports nobody listens on now (held open together while chosen)."""
    socks = []
    try:
        for _ in range(n):
            s = socket.socket()
            s.bind(("127.0.0.1", 0))
            socks.append(s)
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


def _node_ports() -> list[str]:
    object_manager, node_manager, agent_grpc, agent_http, runtime_env, metrics = free_ports(6)
    return [
        f"--object-manager-port={object_manager}",
        f"--node-manager-port={node_manager}",
        f"--dashboard-agent-grpc-port={agent_grpc}",
        f"--dashboard-agent-listen-port={agent_http}",
        f"--runtime-env-agent-port={runtime_env}",
        f"--metrics-export-port={metrics}",
    ]


@dataclass
class LocalCluster:
    """Start with :meth:`start`, stop with :meth:`stop` (idempotent)."""

    root: Path
    head_cpus: int = 1
    worker_cpus: int = 1
    address: str = ""
    groups: dict[str, int] = field(default_factory=dict)

    def start(self) -> LocalCluster:
        self.root.mkdir(parents=True, exist_ok=True)
        gcs, dashboard = free_ports(2)
        self.address = f"127.0.0.2:{gcs}"
        self._ray_start(
            "head",
            [
                "--head",
                "--node-ip-address=127.0.0.2",
                f"--port={gcs}",
                f"--dashboard-port={dashboard}",
                "--include-dashboard=false",
                f"--temp-dir={self.root / 'ray'}",
                f"--num-cpus={self.head_cpus}",
            ],
        )
        self.start_worker()
        return self

    def start_worker(self) -> None:
        """(Re)start the worker node, e.g. after :meth:`kill_worker` (once the head has seen
        the old one die, so that exactly two nodes are live again)."""
        self.wait_for_nodes(1, timeout=180)
        self._ray_start(
            "worker",
            [
                f"--address={self.address}",
                "--node-ip-address=127.0.0.2",
                f"--num-cpus={self.worker_cpus}",
            ],
        )
        self.wait_for_nodes(2)

    def _ray_start(self, name: str, args: list[str], env: dict[str, str] | None = None) -> None:
        log = (self.root / f"ray-start-{name}.log").open("ab")
        proc = subprocess.Popen(
            [_RAY, "start", "--disable-usage-stats", *_node_ports(), *args],
            stdout=log,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
            env={**os.environ, "RAY_USAGE_STATS_ENABLED": "0", **(env or {})},
        )
        self.groups[name] = proc.pid
        if proc.wait(timeout=120) != 0:
            text = (self.root / f"ray-start-{name}.log").read_text(errors="replace")
            self.stop()
            raise RuntimeError(f"ray start ({name}) failed:\n{text[-3000:]}")

    def env(self) -> dict[str, str]:
        """What a driver process needs to join this cluster."""
        return {**os.environ, "RAY_ADDRESS": self.address}

    def alive_nodes(self) -> int:
        """Live nodes, as the head sees them (from this process's Ray connection if any)."""
        import ray

        if ray.is_initialized():
            return sum(1 for n in ray.nodes() if n["Alive"])
        out = subprocess.run(
            [_RAY, "status", f"--address={self.address}"],
            capture_output=True,
            text=True,
            timeout=60,
        ).stdout
        active = out.split("Active:", 1)[-1].split("Pending:", 1)[0]
        return sum(1 for line in active.splitlines() if "node_" in line)

    def wait_for_nodes(self, n: int, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while self.alive_nodes() != n:
            if time.monotonic() > deadline:
                raise RuntimeError(
                    f"the Ray cluster did not reach {n} live nodes (it has {self.alive_nodes()})"
                )
            time.sleep(0.5)

    def kill_worker(self) -> None:
        """Lose the worker node: SIGKILL every process it runs (raylet, agents, workers).
        Returns at once; the head takes a while to declare the node dead."""
        _kill_group(self.groups.pop("worker", 0))

    def stop(self) -> None:
        for name in ("worker", "head"):
            _kill_group(self.groups.pop(name, 0))
        shutil.rmtree(self.root / "ray", ignore_errors=True)


def _kill_group(pgid: int) -> None:
    """SIGKILL process group ``pgid`` and every descendant of its members, until none is
    left: Ray's task workers are children of the raylet but make process groups of their own
    (and a worker whose raylet is gone could still return its task's result)."""
    if pgid <= 0:
        return
    for _ in range(50):
        doomed = _tree(pgid)
        if not doomed:
            return
        for pid in doomed:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
        time.sleep(0.1)


def _tree(pgid: int) -> set[int]:
    """Live members of group ``pgid`` and their descendants (from /proc)."""
    procs: dict[int, tuple[int, int, str]] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        procs[int(entry.name)] = (int(fields[1]), int(fields[2]), fields[0])  # ppid, pgrp, state
    found = {pid for pid, (_, group, state) in procs.items() if group == pgid and state != "Z"}
    grew = True
    while grew:
        kids = {pid for pid, (ppid, _, state) in procs.items() if ppid in found and state != "Z"}
        grew = not kids <= found
        found |= kids
    return found
