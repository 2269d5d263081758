"""Evaluators that fail for real, on cue, for the fault tests (the toy reward otherwise).

Workers run in other processes (pool workers, Ray workers on another node), so the evaluator
keeps its memory in files under ``log``: every attempt of an evaluation leaves
``attempt-<seed>-<n>`` there, which lets an evaluation die on its first ``crashes`` attempts
only, and lets a test count what was simulated and where. Ray gets this module by value
(``register_pickle_by_value``), as its workers cannot import the tests.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from rgdsl.search import Outcome
from rgdsl.search.toy import toy_reward

try:  # Ray's workers cannot import this module: send it by value
    from ray import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
except ImportError:  # pragma: no cover - Ray tests skip without Ray
    pass


@dataclass(frozen=True)
class FaultyEvaluator:
    """The toy reward, except for the evaluations whose seed is in ``fail_seeds``.

    ``how``: ``"sigkill"`` / ``"segv"`` kill the worker process (a segfault as MuJoCo's would
    be), ``"hang"`` never returns, ``"unstable"`` returns an invalid result as a diverged
    simulation does. The failure happens on the first ``crashes`` attempts of each such
    evaluation. Seeds in ``gate_seeds`` wait until the file ``log/open`` exists; ``sleep``
    seconds pass in every evaluation.
    """

    log: str
    fail_seeds: frozenset[int] = frozenset()
    how: str = "sigkill"
    crashes: int = 1_000_000
    gate_seeds: frozenset[int] = frozenset()
    sleep: float = 0.0
    extra: dict[str, str] = field(default_factory=dict)

    def __call__(self, state, seed: int) -> Outcome:
        attempt = _note_attempt(Path(self.log), seed)
        if seed in self.gate_seeds:
            while not (Path(self.log) / "open").exists():
                time.sleep(0.05)
        if self.sleep:
            time.sleep(self.sleep)
        if seed in self.fail_seeds and attempt < self.crashes:
            if self.how == "sigkill":
                os.kill(os.getpid(), signal.SIGKILL)
            elif self.how == "segv":
                os.kill(os.getpid(), signal.SIGSEGV)
            elif self.how == "hang":
                while True:
                    time.sleep(1)
            elif self.how == "unstable":
                return Outcome(None, "simulation unstable: NaN in qacc")
        return toy_reward(state, seed)


def _note_attempt(log: Path, seed: int) -> int:
    """Record one attempt of evaluation ``seed`` (with this pid); its number, 0 first."""
    n = 0
    while True:
        try:
            fd = os.open(log / f"attempt-{seed}-{n}", os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            n += 1
            continue
        os.write(fd, str(os.getpid()).encode())
        os.close(fd)
        return n


def attempts(log: Path) -> dict[int, int]:
    """Attempts per evaluation seed so far."""
    out: dict[int, int] = {}
    for p in log.glob("attempt-*"):
        seed = int(p.name.split("-")[1])
        out[seed] = out.get(seed, 0) + 1
    return out


def attempt_pids(log: Path) -> set[int]:
    return {int(p.read_text() or 0) for p in log.glob("attempt-*")}


def grammar_and_package_file(name: str) -> tuple[str, str | None]:
    """The shipped grammar ``name``'s name and ``rgdsl.__file__``, as a worker sees them."""
    import rgdsl
    from rgdsl.lang import load_grammar

    return load_grammar(name).name, rgdsl.__file__
