"""Fixtures for search tests: the toy space, its reward, and a fresh results store."""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from local_ray import LocalCluster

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


@pytest.fixture(scope="session")
def ray_cluster() -> Iterator[LocalCluster]:
    """A real Ray cluster for the whole session: a head and a worker node, one CPU each.

    Ray is in the test extra, so in CI (``CI=true``) a missing Ray fails rather than skips.
    The folder is short (Ray's socket paths must fit in 107 bytes) and removed afterwards.
    """
    root = Path(tempfile.mkdtemp(prefix="rgray-"))
    cluster = LocalCluster(root)
    try:
        yield cluster.start()
    finally:
        cluster.stop()
        shutil.rmtree(root, ignore_errors=True)


@pytest.fixture
def on_ray_cluster(
    ray_cluster: LocalCluster, monkeypatch: pytest.MonkeyPatch
) -> Iterator[LocalCluster]:
    """RAY_ADDRESS names the session's cluster; the test's Ray connection is closed after it."""
    import ray

    monkeypatch.setenv("RAY_ADDRESS", ray_cluster.address)
    yield ray_cluster
    if ray.is_initialized():
        ray.shutdown()
