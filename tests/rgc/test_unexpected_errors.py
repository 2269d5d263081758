"""The last line of defence: an exception rgdsl did not raise on purpose is still one
paragraph and exit code 1, never a traceback; a bug says it is one, the environment's failures
(a file, memory) say what happened."""

from __future__ import annotations

import pytest
from cli_helpers import rgc


def _failing_with(monkeypatch: pytest.MonkeyPatch, err: BaseException) -> None:
    def fail(*args: object, **kwargs: object) -> None:
        raise err

    monkeypatch.setattr("rgdsl.cli.cmd_derive.load_grammar_arg", fail)


def test_a_bug_is_one_paragraph_that_says_it_is_a_bug(monkeypatch: pytest.MonkeyPatch) -> None:
    _failing_with(monkeypatch, KeyError("graph"))
    result = rgc("derive", "standard", "--random")
    assert result.exit_code == 1
    assert result.output.startswith("error: rgc derive stopped on an internal error (KeyError")
    assert "This is a bug in rgdsl" in result.output and "RGDSL_TRACEBACK=1" in result.output
    assert "Traceback" not in result.output and len(result.output.strip().splitlines()) == 1


def test_the_traceback_is_shown_when_asked_for(monkeypatch: pytest.MonkeyPatch) -> None:
    _failing_with(monkeypatch, KeyError("graph"))
    monkeypatch.setenv("RGDSL_TRACEBACK", "1")
    with pytest.raises(KeyError):
        rgc("derive", "standard", "--random")


def test_an_os_error_names_the_file_and_is_not_called_a_bug(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    _failing_with(monkeypatch, PermissionError(13, "Permission denied", "/srv/grammars/g.rg"))
    result = rgc("derive", "standard", "--random")
    assert result.exit_code == 1
    assert "could not use /srv/grammars/g.rg: permission denied" in result.output
    assert "bug" not in result.output


def test_running_out_of_memory_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    _failing_with(monkeypatch, MemoryError())
    result = rgc("derive", "standard", "--random")
    assert result.exit_code == 1 and "ran out of memory" in result.output


def test_usage_errors_keep_clicks_exit_code_2() -> None:
    result = rgc("derive", "standard", "--no-such-option")
    assert result.exit_code == 2 and "No such option" in result.output
