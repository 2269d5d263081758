"""The original's search logs (CSV) as a new results store.

An imported store records the logs' grammar like a search's store (name, content hash, text),
so ``rgc best -o`` replays its designs; its evaluator identity names the files it came from
instead of an evaluator, so no search ever resumes it as its own or reuses its rewards as
results of this rgdsl's evaluator.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rgdsl.app.grammars import load_grammar_arg

__all__ = ["import_logs"]


def import_logs(
    paths: Sequence[str | Path], grammar: str, output: str | Path, *, terrain: str, algo: str
) -> Any:
    """Create the store ``output`` from the CSV logs ``paths``, searched with ``algo`` on
    ``terrain`` in ``grammar`` (a shipped name, ``.rg`` or ``.dot``). Returns the import
    report (``imported``, ``problems``: each row that does not replay, with file and line)."""
    from rgdsl.store import SearchMeta, Store
    from rgdsl.store.csv_io import import_csv

    g = load_grammar_arg(grammar)
    meta = SearchMeta(
        grammar_name=g.name,
        grammar_hash=g.content_hash,
        grammar_text=g.source_text or "",
        terrain=terrain,
        evaluator_config={"imported_from": [Path(p).name for p in paths]},
        search_config={},
        backend=algo,
        seed=0,
    )
    with Store.create(output, meta) as store:
        return import_csv([str(p) for p in paths], g, store)
