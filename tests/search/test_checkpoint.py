"""Backend checkpoints are versioned JSON data: exact on restore, checked, never unpickled."""

from __future__ import annotations

import json
import os
import pickle
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rgdsl.diag import PluginError, StoreError
from rgdsl.search import SearchBackend, get_backend, run_search
from rgdsl.search.checkpoint import (
    FORMAT,
    VERSION,
    CheckpointError,
    decode_array,
    encode_array,
)
from rgdsl.search.random_search import RandomSearch
from rgdsl.search.toy import ToySpace, toy_reward
from rgdsl.store import Checkpoint

CONFIGS = {
    "random": {"max_tries": 20},
    "mcts": {"max_tries": 2},
    "ghs": {"max_nodes": 16, "opt_iter": 2, "num_samples": 3, "num_iterations": 20},
}


def _backend(name: str, space: ToySpace, seed: int = 0) -> SearchBackend:
    cls = get_backend(name)
    return cls(space, cls.config_from_dict(CONFIGS[name]), seed=seed)


def _advance(backend: SearchBackend, n: int) -> list[tuple[tuple[int, ...], Any]]:
    """``n`` propose/observe rounds; what each proposal was (rules and its info)."""
    out = []
    for _ in range(n):
        p = backend.propose()
        assert p is not None
        out.append((p.state.rules, {k: v for k, v in p.info.items() if not k.startswith("_")}))
        backend.observe(p, toy_reward(p.state))
    return out


@pytest.fixture(scope="module")
def saved() -> dict[str, bytes]:
    """A checkpoint of each backend after a few iterations; MCTS's has a blocked node and is
    mid-iteration (a leaf with failed playouts), so every field of its state is exercised."""
    space = ToySpace()
    blobs = {}
    for name, rounds in {"random": 8, "mcts": 25, "ghs": 8}.items():
        backend = _backend(name, space, seed=3)
        _advance(backend, rounds)
        if name == "mcts":
            assert backend.nblocked and backend.leaf is not None and backend.tries
        blobs[name] = backend.checkpoint()
    return blobs


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_a_restored_backend_checkpoints_to_the_same_bytes(
    space: ToySpace, saved: dict[str, bytes], name: str
) -> None:
    fresh = _backend(name, space, seed=99)
    fresh.restore(saved[name])
    assert fresh.checkpoint() == saved[name]


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_a_restored_backend_continues_exactly_as_the_original(space: ToySpace, name: str) -> None:
    original = _backend(name, space, seed=3)
    _advance(original, 6)
    copy = _backend(name, space, seed=99)
    copy.restore(original.checkpoint())
    assert _advance(copy, 6) == _advance(original, 6)  # GHS: predicted values equal, not close


def test_a_checkpoint_is_versioned_json(saved: dict[str, bytes]) -> None:
    data = json.loads(saved["mcts"])
    assert (data["format"], data["version"], data["backend"]) == (FORMAT, VERSION, "mcts")
    assert data["rng"]["bit_generator"] == "PCG64"


def test_ghs_weights_are_stored_as_arrays_not_pickles(saved: dict[str, bytes]) -> None:
    model = json.loads(saved["ghs"])["state"]["model"]
    assert all(set(v) == {"dtype", "shape", "data"} for v in model.values())
    assert {v["dtype"] for v in model.values()} == {"float32"}  # the default numerics


@pytest.mark.parametrize("dtype", ["float64", "float32", "int64", "bool", "uint8"])
def test_arrays_round_trip_bit_exactly(dtype: str) -> None:
    a = (np.random.default_rng(0).standard_normal((3, 4, 2)) * 100).astype(dtype)
    back = decode_array(json.loads(json.dumps(encode_array(a))), "x", dtype=dtype, shape=(3, 4, 2))
    assert back.dtype == a.dtype and back.tobytes() == a.tobytes()


def test_an_array_claiming_more_data_than_it_holds_is_refused_before_decoding() -> None:
    fake = {"dtype": "float64", "shape": [10**9, 10**9], "data": "AAAA"}
    with pytest.raises(CheckpointError, match=r"x: data is not \d+ bytes"):
        decode_array(fake, "x")


class _Planted:
    """A pickle that, if ever loaded, creates a marker file."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple[Any, ...]:
        return (Path.touch, (self.marker,))


def _store_with_checkpoint(new_store, space, blob: bytes, name: str = "random"):
    backend = _backend(name, space)
    store = new_store(backend)
    run_search(backend, space, toy_reward, store, iterations=3, seed=0)
    last = store.last_checkpoint()
    store.save_checkpoint(Checkpoint(last.next_index, last.iterations_done, name, blob))
    return store


def test_a_planted_pickle_checkpoint_is_not_executed(tmp_path: Path, space, new_store) -> None:
    marker = tmp_path / "pwned"
    pickle.loads(pickle.dumps(_Planted(tmp_path / "works")))  # the pickle is live
    assert (tmp_path / "works").exists()
    store = _store_with_checkpoint(new_store, space, pickle.dumps(_Planted(marker)))
    with pytest.raises(StoreError) as err:
        run_search(_backend("random", space), space, toy_reward, store, iterations=5, seed=0)
    assert not marker.exists()
    text = str(err.value)
    assert str(store.path) in text and "is a pickle" in text and "not loaded" in text
    assert "--store" in text and "DELETE FROM checkpoints" in text


def _edit(blob: bytes, change: Callable[[dict], None]) -> bytes:
    data = json.loads(blob)
    change(data)
    return json.dumps(data).encode()


def _set(path: tuple[Any, ...], value: Any) -> Callable[[dict], None]:
    def change(data: dict) -> None:
        for key in path[:-1]:
            data = data[key]
        data[path[-1]] = value

    return change


def _first_node(data: dict) -> list:
    return next(iter(data["state"]["nodes"].values()))


BROKEN: dict[str, tuple[str, Callable[[bytes], bytes], str]] = {
    "garbage": ("random", lambda b: b"\x00\xffgarbage", "not checkpoint JSON"),
    "truncated": ("random", lambda b: b[: len(b) // 2], "not checkpoint JSON"),
    "not an object": ("random", lambda b: b"[1, 2]", "expected an object"),
    "deep nesting": ("random", lambda b: b"[" * 100_000, "not checkpoint JSON"),
    "no format": ("random", lambda b: _edit(b, lambda d: d.pop("format")), "not an rgdsl"),
    "newer version": ("random", lambda b: _edit(b, _set(("version",), 2)), "a newer rgdsl"),
    "other backend": ("random", lambda b: _edit(b, _set(("backend",), "mcts")), "from backend"),
    "bad rng": ("random", lambda b: _edit(b, _set(("rng", "state", "state"), "x")), "rng"),
    "foreign rng": (
        "random",
        lambda b: _edit(b, _set(("rng", "bit_generator"), "MT19937")),
        "not a PCG64",
    ),
    "text count": ("random", lambda b: _edit(b, _set(("state", "tries"), "3")), "state.tries"),
    "negative": ("random", lambda b: _edit(b, _set(("iterations_done",), -1)), "out of range"),
    "missing key": (
        "random",
        lambda b: _edit(b, lambda d: d["state"].pop("proposed")),
        "missing 'proposed'",
    ),
    "short node": (
        "mcts",
        lambda b: _edit(b, lambda d: _first_node(d).pop()),
        "expected 6 items",
    ),
    "action out of range": (
        "mcts",
        lambda b: _edit(b, lambda d: _first_node(d)[4].append([99, 1, 0.5, 0.5])),
        "99 is out of range",
    ),
    "leaf that does not replay": (
        "mcts",
        lambda b: _edit(b, _set(("state", "leaf"), [[], [3, 3]])),
        "state.leaf",
    ),
    "wrong weight shape": (
        "ghs",
        lambda b: _edit(
            b, lambda d: next(iter(d["state"]["model"].values())).update(shape=[1, 2, 3])
        ),
        "shape",
    ),
    "missing weights": (
        "ghs",
        lambda b: _edit(b, _set(("state", "model"), {})),
        "not this value network",
    ),
    "pool state without a value": (
        "ghs",
        lambda b: _edit(b, lambda d: d["state"]["vhat"].clear()),
        "has no entry in state.vhat",
    ),
    "foreign optimizer": (
        "ghs",
        lambda b: _edit(b, _set(("state", "optimizer", "param_groups"), [{"lr": 1}])),
        "optimizer",
    ),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_damaged_checkpoint_is_a_clear_store_error(
    saved: dict[str, bytes], space, new_store, case: str
) -> None:
    name, damage, detail = BROKEN[case]
    store = _store_with_checkpoint(new_store, space, damage(saved[name]), name=name)
    with pytest.raises(StoreError) as err:
        run_search(_backend(name, space), space, toy_reward, store, iterations=5, seed=0)
    text = str(err.value)
    assert text.startswith(f"{store.path}: its checkpoint") and "cannot be restored" in text
    assert detail in text


def test_a_store_without_checkpoints_resumes_by_replaying_from_the_start(space, new_store) -> None:
    """What the damaged-checkpoint error offers: drop the checkpoints, resume exactly."""
    ref_backend = _backend("mcts", space)
    ref = new_store(ref_backend, name="ref.sqlite")
    run_search(ref_backend, space, toy_reward, ref, iterations=12, seed=0)
    first = _backend("mcts", space)
    store = new_store(first)
    run_search(first, space, toy_reward, store, iterations=6, seed=0)
    store._conn.execute("DELETE FROM checkpoints")
    calls = []

    def counting(state, seed):
        calls.append(seed)
        return toy_reward(state, seed)

    before = store.count_evaluations()
    run_search(_backend("mcts", space), space, counting, store, iterations=12, seed=0)
    rows = [(r.eval_index, r.rule_indices, r.reward) for r in store.iter_evaluations()]
    assert rows == [(r.eval_index, r.rule_indices, r.reward) for r in ref.iter_evaluations()]
    assert len(calls) == len(rows) - before


class _Leaky(RandomSearch):
    name = "leaky"

    def get_state(self) -> dict[str, Any]:
        return {"rng": self.rng}  # not data


def test_a_backend_whose_state_is_not_data_is_a_plugin_error(space) -> None:
    with pytest.raises(PluginError, match="'leaky' returned a checkpoint state that is not JSON"):
        _Leaky(space).checkpoint()


def _paths(value: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every place in a JSON tree (encoded arrays count as one leaf each)."""
    out = [prefix]
    if isinstance(value, dict) and set(value) != {"dtype", "shape", "data"}:
        for k, v in value.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out += _paths(v, (*prefix, i))
    return out


JSON = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**70), 2**70)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner),
    max_leaves=8,
)


def _mutate(blob: bytes, where: int, value: Any, delete: bool) -> bytes:
    data = json.loads(blob)
    paths = _paths(data)[1:]
    path = paths[where % len(paths)]
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if delete:
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return json.dumps(data).encode()


def _restores_or_refuses(name: str, blob: bytes) -> None:
    backend = _backend(name, ToySpace(), seed=1)
    try:
        backend.restore(blob)
    except CheckpointError:
        return
    _advance(backend, 2)  # a checkpoint that restores must also run


_FUZZ = dict(deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.mark.parametrize("name", sorted(CONFIGS))
@settings(max_examples=30, derandomize=True, **_FUZZ)
@given(where=st.integers(0, 10**6), value=JSON, delete=st.booleans())
def test_a_mutated_checkpoint_restores_or_is_refused_cleanly(
    saved: dict[str, bytes], name: str, where: int, value: Any, delete: bool
) -> None:
    _restores_or_refuses(name, _mutate(saved[name], where, value, delete))


@pytest.mark.fuzz
@pytest.mark.parametrize("name", sorted(CONFIGS))
@settings(max_examples=int(os.environ.get("RGDSL_FUZZ_EXAMPLES", "1000")), **_FUZZ)
@given(where=st.integers(0, 10**6), value=JSON, delete=st.booleans())
def test_fuzz_long_mutated_checkpoints(
    saved: dict[str, bytes], name: str, where: int, value: Any, delete: bool
) -> None:
    _restores_or_refuses(name, _mutate(saved[name], where, value, delete))
