"""A search driver as its own process, for the tests that kill it: ``python drive.py CONFIG``.

CONFIG is a JSON file: ``store``, ``log`` (the FaultyEvaluator's folder), ``iterations``,
``jobs``, ``executor`` (``process`` or ``ray``), ``gate_seeds``, ``asynchronous``. It writes
``log/driver-<pid>`` when it starts, runs a random search of the toy space and prints
``done``.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from faulty import FaultyEvaluator

from rgdsl.search import get_backend, run_search
from rgdsl.search.executors import make_executor
from rgdsl.search.toy import ToySpace
from rgdsl.store import SearchMeta, Store


def main(config_path: str) -> None:
    cfg = json.loads(Path(config_path).read_text())
    (Path(cfg["log"]) / f"driver-{os.getpid()}").touch()
    space = ToySpace()
    cls = get_backend("random")
    backend = cls(space, cls.config_from_dict({"max_tries": 50}), seed=0)
    ident = space.identity()
    meta = SearchMeta(
        grammar_name=ident["grammar"],
        grammar_hash=ident["grammar_hash"],
        grammar_text="",
        terrain="toy",
        evaluator_config={"kind": "toy"},
        search_config=backend.config_dict(),
        backend=backend.name,
        seed=0,
        batch=cfg["jobs"],
    )
    evaluate = FaultyEvaluator(cfg["log"], gate_seeds=frozenset(cfg.get("gate_seeds", [])))
    executor = make_executor(cfg["executor"], cfg["jobs"])
    store, _ = Store.open_or_create(cfg["store"], meta)
    with store:
        run_search(
            backend,
            space,
            evaluate,
            store,
            iterations=cfg["iterations"],
            seed=0,
            workers=cfg["jobs"],
            executor=executor,
            asynchronous=cfg.get("asynchronous", False),
        )
    executor.shutdown()
    print("done", flush=True)


if __name__ == "__main__":
    main(sys.argv[1])
