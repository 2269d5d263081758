"""The best designs of a results store, and their design files.

A design evaluated several times (another seed, a resumed run) counts once, with its best valid
reward, as the paper's V̂ does; ties go to the earlier evaluation, so a ranking never depends on
the order rows come back in. Invalid evaluations never rank, and neither do screened-out ones
(a screening search's cheap score is no score: only full-fidelity rewards rank, see
:mod:`rgdsl.app.screening`). The design files replay each
design's derivation in the grammar the store recorded, and their names take a sanitised part
of the stored design hash (:func:`safe_name`): a store can come from anyone.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rgdsl.store import EvaluationRecord, Store

__all__ = ["RankedDesign", "best_designs", "design_file_name", "rank", "safe_name", "write_design"]


@dataclass(frozen=True)
class RankedDesign:
    """A design's place in a ranking (1 is best) and its best valid evaluation."""

    rank: int
    record: EvaluationRecord


def rank(records: Iterable[EvaluationRecord], top: int | None = None) -> list[RankedDesign]:
    """The ``top`` designs of ``records`` (all when ``None``), best first (see the module
    docstring for the rules)."""
    by_design: dict[str, EvaluationRecord] = {}
    for r in records:
        if r.reward is None or r.fidelity != "full":
            continue
        seen = by_design.get(r.design_hash)
        if (
            seen is None
            or r.reward > seen.reward
            or (  # type: ignore[operator]
                r.reward == seen.reward and r.eval_index < seen.eval_index
            )
        ):
            by_design[r.design_hash] = r
    ordered = sorted(by_design.values(), key=lambda r: (-r.reward, r.eval_index))  # type: ignore[operator]
    return [RankedDesign(i, r) for i, r in enumerate(ordered[:top], start=1)]


def best_designs(store: Store, top: int | None = None) -> list[RankedDesign]:
    """The ``top`` designs of ``store`` by their best valid reward."""
    return rank(store.iter_evaluations(), top)


def safe_name(design_hash: str, length: int = 12) -> str:
    """A file-name part from a stored design hash: every character outside
    ``[A-Za-z0-9_-]`` (path separators, dots, control characters) becomes ``_`` and a hash
    with nothing usable is ``design``."""
    text = "".join(c if c.isascii() and (c.isalnum() or c in "-_") else "_" for c in design_hash)
    return text[:length].strip("_") or "design"


def design_file_name(ranked: RankedDesign) -> str:
    """``best-RR-HASH.json``: the rank first, so the files list in ranking order."""
    return f"best-{ranked.rank:02d}-{safe_name(ranked.record.design_hash)}.json"


def write_design(path: Path, grammar: object, ranked: RankedDesign, *, where: str) -> None:
    """Write ``ranked``'s design file at ``path`` by replaying its rule indices in ``grammar``.

    StoreError naming ``where`` (the store) when the indices do not replay: the store was
    damaged or edited, since every stored design was derived in that grammar.
    """
    from rgdsl.derive import replay_indices
    from rgdsl.derive.designfile import save_design
    from rgdsl.diag import DeriveError, StoreError

    r = ranked.record
    try:
        derivation = replay_indices(grammar, r.rule_indices)  # type: ignore[arg-type]
    except DeriveError as err:
        raise StoreError(
            f"{where}: evaluation {r.eval_index} (rank {ranked.rank}) does not replay in the "
            f"store's grammar {getattr(grammar, 'name', '?')!r}: {err}. The store is damaged "
            f"or was edited; `rgc best` without -o still lists its designs."
        ) from None
    save_design(path, grammar, derivation)  # type: ignore[arg-type]
