"""An evaluator whose first evaluations wait for each other, to show they ran at once.

Kept apart from :mod:`faulty` (which imports Ray for its by-value pickling) so that a pool
worker unpickling it imports nothing heavy.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path

from rgdsl.search import Outcome
from rgdsl.search.toy import toy_reward


@dataclass(frozen=True)
class Rendezvous:
    """The toy reward, but each evaluation first waits (up to ``patience`` s) until ``meet``
    evaluations have started, counted by the files they leave under ``log``.

    With ``meet`` equal to the number of workers, the first ``meet`` evaluations can only all
    start if they run at the same time, each in its own worker: a pool that ran them one
    after another would make the first wait out its patience alone, so the test sees one
    worker, not ``meet``. (The wait is a fallback against a hang, not what the test measures.)
    """

    log: str
    meet: int = 2
    patience: float = 60.0

    def __call__(self, state, seed: int) -> Outcome:
        _note_start(Path(self.log), seed)
        give_up = time.monotonic() + self.patience
        while len(list(Path(self.log).glob("started-*"))) < self.meet:
            if time.monotonic() > give_up:
                break
            time.sleep(0.01)
        return toy_reward(state, seed)


def _note_start(log: Path, seed: int) -> None:
    """Leave ``started-<seed>-<pid>`` under ``log``: one file per evaluation started."""
    (log / f"started-{seed}-{os.getpid()}").touch()
