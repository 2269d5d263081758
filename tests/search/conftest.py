"""Fixtures for search tests: the toy space, its reward, and a fresh results store."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from rgdsl.search import SearchBackend
from rgdsl.search.toy import ToySpace
from rgdsl.store import SearchMeta, Store


def meta_for(backend: SearchBackend, *, seed: int = 0, batch: int = 1) -> SearchMeta:
    ident = backend.space.identity()
    return SearchMeta(
        grammar_name=ident["grammar"],
        grammar_hash=ident["grammar_hash"],
        grammar_text="",
        terrain="toy",
        evaluator_config={"kind": "toy"},
        search_config=backend.config_dict(),
        backend=backend.name,
        seed=seed,
        batch=batch,
    )


@pytest.fixture
def space() -> ToySpace:
    return ToySpace()


@pytest.fixture
def new_store(tmp_path: Path) -> Callable[..., Store]:
    """``new_store(backend, seed=0, batch=1, name="run.sqlite")`` → an open, writable store."""
    opened: list[Store] = []

    def make(backend: SearchBackend, *, seed: int = 0, batch: int = 1, name: str = "run.sqlite"):
        store, _ = Store.open_or_create(tmp_path / name, meta_for(backend, seed=seed, batch=batch))
        opened.append(store)
        return store

    yield make
    for store in opened:
        store.close()


@pytest.fixture
def make_meta() -> Callable[..., SearchMeta]:
    return meta_for
