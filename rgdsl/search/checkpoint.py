"""Backend checkpoints as data: versioned JSON with arrays, validated on load, never unpickled.

A results store can come from anyone, and resuming it restores its checkpoint, so restoring
must not be able to run code: no pickle, no ``torch.load``. A checkpoint is UTF-8 JSON::

    {"format": "rgdsl-checkpoint", "version": 1, "backend": "mcts",
     "iterations_done": 12, "rng": {...numpy bit_generator.state...}, "state": {...}}

``state`` is the backend's :meth:`~rgdsl.search.base.SearchBackend.get_state`: dicts, lists,
strings, numbers (floats round-trip exactly, ``-Infinity`` and ``NaN`` included), booleans and
``None``, with arrays and tensors as :func:`encode_array` objects (dtype, shape and the
little-endian bytes in base64). Every backend's ``set_state`` checks the types, shapes and
ranges of what it reads with the ``as_*`` helpers here, which raise :class:`CheckpointError`
saying where in the checkpoint the problem is; the driver turns that into a StoreError naming
the store.
"""

from __future__ import annotations

import base64
import binascii
import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from rgdsl.diag import PluginError

__all__ = [
    "FORMAT",
    "VERSION",
    "CheckpointError",
    "as_bool",
    "as_dict",
    "as_float",
    "as_int",
    "as_list",
    "as_str",
    "decode_array",
    "dump",
    "encode_array",
    "field",
    "load",
    "restore_rng",
]

FORMAT = "rgdsl-checkpoint"
VERSION = 1

#: dtypes an encoded array may have (what backends store; anything else is refused)
_DTYPES = frozenset({"bool", "uint8", "int32", "int64", "float16", "float32", "float64"})


class CheckpointError(ValueError):
    """A checkpoint that cannot be restored; the message says where in it and why."""


# -- the envelope -------------------------------------------------------------------------


def dump(backend: str, iterations_done: int, rng: np.random.Generator, state: Any) -> bytes:
    """The checkpoint blob of a backend (see the module docstring)."""
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "backend": backend,
        "iterations_done": iterations_done,
        "rng": rng.bit_generator.state,
        "state": state,
    }
    try:
        text = json.dumps(payload, separators=(",", ":"))
    except (TypeError, ValueError) as err:
        raise PluginError(
            f"search backend {backend!r} returned a checkpoint state that is not JSON data "
            f"({err}). get_state must return dicts, lists, strings, numbers, booleans and "
            f"None, with arrays as rgdsl.search.checkpoint.encode_array(...)."
        ) from err
    return text.encode("utf-8")


def load(blob: bytes, backend: str) -> dict[str, Any]:
    """The checked envelope of ``blob``: ``iterations_done``, ``rng`` and ``state``."""
    if blob[:1] == b"\x80":
        raise CheckpointError(
            "it is a pickle, written by an rgdsl from before checkpoints became data-only, "
            "and is not loaded: a pickle can run code"
        )
    try:
        data = json.loads(blob.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError) as err:
        raise CheckpointError(f"it is not checkpoint JSON ({_reason(err)})") from None
    data = as_dict(data, "the checkpoint")
    if data.get("format") != FORMAT:
        raise CheckpointError(f'it is not an rgdsl checkpoint (no "format": {FORMAT!r})')
    version = as_int(field(data, "version", "the checkpoint"), "version", low=1)
    if version != VERSION:
        raise CheckpointError(
            f"it has format version {version}, and this rgdsl reads version {VERSION} "
            f"(it was written by {'a newer' if version > VERSION else 'an older'} rgdsl)"
        )
    written_by = as_str(field(data, "backend", "the checkpoint"), "backend")
    if written_by != backend:
        raise CheckpointError(f"it is from backend {written_by!r}, not {backend!r}")
    return {
        "iterations_done": as_int(
            field(data, "iterations_done", "the checkpoint"), "iterations_done", low=0
        ),
        "rng": field(data, "rng", "the checkpoint"),
        "state": as_dict(field(data, "state", "the checkpoint"), "state"),
    }


def restore_rng(rng: np.random.Generator, state: Any, where: str = "rng") -> None:
    """Set ``rng`` to a saved ``bit_generator.state`` (same bit generator only)."""
    state = as_dict(state, where)
    kind = type(rng.bit_generator).__name__
    if state.get("bit_generator") != kind:
        raise CheckpointError(f"{where}: not a {kind} generator state")
    try:
        rng.bit_generator.state = state
    except (TypeError, ValueError, KeyError, OverflowError) as err:
        raise CheckpointError(f"{where}: not a valid {kind} state ({_reason(err)})") from None


def _reason(err: BaseException) -> str:
    text = str(err)
    return text if len(text) <= 200 else text[:197] + "..."


# -- arrays -------------------------------------------------------------------------------


def encode_array(array: Any) -> dict[str, Any]:
    """``{"dtype", "shape", "data"}`` for a numpy array (or a CPU tensor's ``.numpy()``)."""
    a = np.asarray(array)
    if a.dtype.name not in _DTYPES:
        raise TypeError(f"cannot checkpoint an array of dtype {a.dtype}")
    raw = np.ascontiguousarray(a, dtype=a.dtype.newbyteorder("<")).tobytes()
    return {
        "dtype": a.dtype.name,
        "shape": list(a.shape),
        "data": base64.b64encode(raw).decode("ascii"),
    }


def decode_array(
    value: Any,
    where: str,
    *,
    dtype: str | None = None,
    shape: tuple[int, ...] | None = None,
) -> np.ndarray:
    """The array :func:`encode_array` made, checked against ``dtype`` and ``shape`` if given."""
    obj = as_dict(value, where)
    name = as_str(field(obj, "dtype", where), f"{where}.dtype")
    if name not in _DTYPES:
        raise CheckpointError(f"{where}: unsupported dtype {name!r}")
    if dtype is not None and name != dtype:
        raise CheckpointError(f"{where}: dtype {name}, expected {dtype}")
    dims = tuple(
        as_int(d, f"{where}.shape[{i}]", low=0)
        for i, d in enumerate(as_list(field(obj, "shape", where), f"{where}.shape"))
    )
    if shape is not None and dims != tuple(shape):
        raise CheckpointError(f"{where}: shape {list(dims)}, expected {list(shape)}")
    text = as_str(field(obj, "data", where), f"{where}.data")
    kind = np.dtype(name).newbyteorder("<")
    expected = math.prod(dims) * kind.itemsize
    if len(text) != 4 * math.ceil(expected / 3):  # checked before decoding anything large
        raise CheckpointError(f"{where}: data is not {expected} bytes for shape {list(dims)}")
    try:
        raw = base64.b64decode(text, validate=True)
    except (binascii.Error, ValueError):
        raise CheckpointError(f"{where}: data is not base64") from None
    if len(raw) != expected:
        raise CheckpointError(f"{where}: data is not {expected} bytes for shape {list(dims)}")
    return np.frombuffer(raw, dtype=kind).astype(np.dtype(name)).reshape(dims)


# -- checked reads ------------------------------------------------------------------------


def field(obj: Mapping[str, Any], key: str, where: str) -> Any:
    """``obj[key]``, or a CheckpointError saying it is missing."""
    try:
        return obj[key]
    except KeyError:
        raise CheckpointError(f"{where}: missing {key!r}") from None


def as_dict(value: Any, where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise CheckpointError(f"{where}: expected an object, found {_kind(value)}")
    return value


def as_list(value: Any, where: str, *, length: int | None = None) -> list[Any]:
    if not isinstance(value, list):
        raise CheckpointError(f"{where}: expected a list, found {_kind(value)}")
    if length is not None and len(value) != length:
        raise CheckpointError(f"{where}: expected {length} items, found {len(value)}")
    return value


def as_str(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise CheckpointError(f"{where}: expected a string, found {_kind(value)}")
    return value


def as_bool(value: Any, where: str) -> bool:
    if not isinstance(value, bool):
        raise CheckpointError(f"{where}: expected true or false, found {_kind(value)}")
    return value


def as_int(value: Any, where: str, *, low: int | None = None, high: int | None = None) -> int:
    """An integer (not a boolean) in ``[low, high)``."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise CheckpointError(f"{where}: expected an integer, found {_kind(value)}")
    if (low is not None and value < low) or (high is not None and value >= high):
        bounds = f">= {low}" if high is None else f"in [{low if low is not None else ''}, {high})"
        raise CheckpointError(f"{where}: {value} is out of range (expected {bounds})")
    return value


def as_float(value: Any, where: str, *, nonfinite: bool = False) -> float:
    """A finite number, or with ``nonfinite`` any float (±infinity, NaN): statistics of
    whatever rewards a search saw, which resume must restore exactly as they were."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise CheckpointError(f"{where}: expected a number, found {_kind(value)}")
    number = float(value)
    if not nonfinite and not math.isfinite(number):
        raise CheckpointError(f"{where}: {number} is not allowed here")
    return number


def _kind(value: Any) -> str:
    names = {dict: "an object", list: "a list", str: "a string", bool: "a boolean"}
    if value is None:
        return "null"
    if isinstance(value, int | float) and not isinstance(value, bool):
        return f"the number {value}"
    return names.get(type(value), type(value).__name__)
