"""Reading an evaluation result (``rgc eval -o``): a damaged file is one clear sentence."""

from __future__ import annotations

import json

import pytest

from rgdsl.diag import DesignFileError
from rgdsl.exec import EvalResult, load_result
from rgdsl.exec.evaluate import RESULT_FORMAT, RESULT_VERSION

HEADER = {"format": RESULT_FORMAT, "version": RESULT_VERSION}


def _read(data: object) -> EvalResult:
    return EvalResult.from_json(json.dumps(data), source="r.json")


def test_a_minimal_result_reads() -> None:
    back = _read({**HEADER, "reward": 1.5, "valid": True})
    assert back.reward == 1.5 and back.valid


def test_a_result_without_its_reward_names_the_field() -> None:
    with pytest.raises(DesignFileError, match=r"r\.json: the result has no 'reward' field"):
        _read({**HEADER, "valid": True})


def test_a_field_of_the_wrong_type_names_the_field_and_the_type() -> None:
    with pytest.raises(DesignFileError, match="'reward' must be a number or null, got \"high\""):
        _read({**HEADER, "reward": "high", "valid": True})


def test_a_boolean_is_not_a_number() -> None:
    with pytest.raises(DesignFileError, match="'seed' must be an integer, got true"):
        _read({**HEADER, "reward": None, "valid": False, "seed": True})


def test_ragged_controls_are_a_clear_error() -> None:
    with pytest.raises(DesignFileError, match="every row as long as the others"):
        _read({**HEADER, "reward": 1.0, "valid": True, "controls": [[1.0, 2.0], [3.0]]})


def test_broken_json_names_line_and_column() -> None:
    with pytest.raises(DesignFileError, match=r"r\.json: not JSON \(line 2, column 1"):
        EvalResult.from_json('{"format":\n}', source="r.json")


def test_deeply_nested_json_is_a_clear_error() -> None:
    with pytest.raises(DesignFileError, match="nested too deeply"):
        EvalResult.from_json("[" * 100_000 + "]" * 100_000, source="r.json")


def test_a_file_that_is_not_utf8_is_a_clear_error(tmp_path) -> None:
    path = tmp_path / "r.json"
    path.write_bytes(b"\xff\xfe{}")
    with pytest.raises(DesignFileError, match="invalid UTF-8"):
        load_result(path)
