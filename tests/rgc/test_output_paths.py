"""Every command that writes a file checks the path before working and writes atomically.

Each command is tried with an output in a missing folder, below a file and in a folder no file
can be created in; each must refuse up front with one sentence naming the option and the path,
exit 1, write nothing and run nothing (no evaluation, no search).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from cli_helpers import FROZEN_LAKE, rgc
from rgdsl.cli.paths import atomic_output, check_output, write_text

from rgdsl.diag import ConfigError

#: command line with ``OUT`` where the bad output path goes; the option it is given to
COMMANDS: dict[str, tuple[Callable[[dict[str, Path], Path, Path], list[str]], str, str]] = {
    "export -o": (lambda i, out, ok: ["export", str(i["design"]), "-o", str(out)], "-o", ".xml"),
    "export --provenance": (
        lambda i, out, ok: ["export", str(i["design"]), "--provenance", str(out)],
        "--provenance",
        ".json",
    ),
    "render -o": (lambda i, out, ok: ["render", str(i["design"]), "-o", str(out)], "-o", ".png"),
    "render --video": (
        lambda i, out, ok: ["render", str(i["design"]), "-o", str(ok), "--video", str(out)],
        "--video",
        ".gif",
    ),
    "eval -o": (
        lambda i, out, ok: ["eval", str(i["design"]), "--profile", "tiny", "-o", str(out)],
        "-o",
        ".json",
    ),
    "eval --video": (
        lambda i, out, ok: ["eval", str(i["design"]), "--profile", "tiny", "--video", str(out)],
        "--video",
        ".gif",
    ),
    "derive -o": (
        lambda i, out, ok: ["derive", "standard", "--indices", FROZEN_LAKE, "-o", str(out)],
        "-o",
        ".json",
    ),
    "import-dot -o": (
        lambda i, out, ok: ["import-dot", str(i["dot"]), "-o", str(out)],
        "-o",
        ".rg",
    ),
    "show -o": (lambda i, out, ok: ["show", str(i["design"]), "-o", str(out)], "-o", ".dot"),
    "results --csv -o": (
        lambda i, out, ok: ["results", str(i["store"]), "--csv", "-o", str(out)],
        "-o",
        ".csv",
    ),
    "results import -o": (
        lambda i, out, ok: [
            "results",
            "import",
            str(i["csv"]),
            "--grammar",
            "standard",
            "-o",
            str(out),
        ],
        "-o",
        ".sqlite",
    ),
    "best -o": (lambda i, out, ok: ["best", str(i["store"]), "-o", str(out)], "-o", ""),
    "plot -o": (lambda i, out, ok: ["plot", str(i["store"]), "-o", str(out)], "-o", ".png"),
    "search --store": (
        lambda i, out, ok: [
            "search",
            "standard",
            "--algo",
            "random",
            "-n",
            "1",
            "--profile",
            "tiny",
            "--store",
            str(out),
        ],
        "--store",
        ".sqlite",
    ),
}


@pytest.fixture(autouse=True)
def nothing_simulates(monkeypatch: pytest.MonkeyPatch) -> None:
    """A bad output path must stop a command before any evaluation starts."""

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("an evaluation ran although the output path is bad")

    monkeypatch.setattr("rgdsl.exec.evaluate", refuse)
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", refuse)


def _refused(result: object, option: str, out: Path, words: str) -> None:
    text = result.output  # type: ignore[attr-defined]
    assert result.exit_code == 1, text  # type: ignore[attr-defined]
    assert f"{option} {out}" in text and words in text, text
    assert "Traceback" not in text and len(text.strip().splitlines()) == 1, text


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_output_in_a_missing_folder_is_refused_before_any_work(
    command: str, inputs: dict[str, Path], tmp_path: Path
) -> None:
    argv, option, suffix = COMMANDS[command]
    if command == "best -o":
        pytest.skip("rgc best -o DIR creates the folder it is given, parents included")
    out = tmp_path / "missing" / f"out{suffix}"
    result = rgc(*argv(inputs, out, tmp_path / "ok.png"))
    _refused(result, option, out, "does not exist")
    assert not (tmp_path / "missing").exists() and not (tmp_path / "ok.png").exists()


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_output_below_a_file_is_refused_before_any_work(
    command: str, inputs: dict[str, Path], tmp_path: Path
) -> None:
    argv, option, suffix = COMMANDS[command]
    blocker = tmp_path / "a-file"
    blocker.write_text("keep me")
    out = blocker / "sub" / f"out{suffix}"
    result = rgc(*argv(inputs, out, tmp_path / "ok.png"))
    _refused(result, option, out, "is a file, not a folder")
    assert blocker.read_text() == "keep me" and not (tmp_path / "ok.png").exists()


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_output_in_an_unwritable_folder_is_refused_before_any_work(
    command: str, inputs: dict[str, Path], tmp_path: Path, unwritable_dir: Path
) -> None:
    argv, option, suffix = COMMANDS[command]
    out = unwritable_dir / f"rgc-test-out{suffix}"
    result = rgc(*argv(inputs, out, tmp_path / "ok.png"))
    _refused(result, option, out, "cannot create")
    assert not out.exists() and not (tmp_path / "ok.png").exists()


def test_eval_checks_its_output_before_the_evaluation(
    inputs: dict[str, Path], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    ran: list[bool] = []
    monkeypatch.setattr("rgdsl.exec.evaluate", lambda *a, **k: ran.append(True))
    out = tmp_path / "nowhere" / "result.json"
    result = rgc("eval", str(inputs["design"]), "--profile", "tiny", "-o", str(out))
    assert result.exit_code == 1 and not ran


def test_an_output_that_is_a_folder_is_a_usage_error(inputs: dict[str, Path], tmp_path: Path):
    result = rgc("export", str(inputs["design"]), "-o", str(tmp_path))
    assert result.exit_code == 2 and "is a directory" in result.output
    assert "Traceback" not in result.output


def test_check_output_refuses_a_folder(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="this is a folder; give the name of a file"):
        check_output(tmp_path, "-o")


def test_an_unsupported_video_type_is_refused_before_the_evaluation(
    inputs: dict[str, Path], tmp_path: Path
) -> None:
    out = tmp_path / "clip.avi"
    result = rgc("eval", str(inputs["design"]), "--profile", "tiny", "--video", str(out))
    _refused(result, "--video", out, "use .gif or .mp4")


def test_an_unknown_plot_format_is_refused(inputs: dict[str, Path], tmp_path: Path) -> None:
    out = tmp_path / "curve.xyz"
    result = rgc("plot", str(inputs["store"]), "-o", str(out))
    _refused(result, "-o", out, "matplotlib cannot write")


def test_a_special_file_such_as_dev_null_is_written_in_place(inputs: dict[str, Path]) -> None:
    devnull = Path("/dev/null")
    if not devnull.exists():
        pytest.skip("no /dev/null here")
    result = rgc("export", str(inputs["design"]), "-o", str(devnull))
    assert result.exit_code == 0, result.output
    assert devnull.is_char_device()


def test_a_good_output_is_written_whole_with_no_temporary_file_left(
    inputs: dict[str, Path], tmp_path: Path
) -> None:
    out = tmp_path / "robot.xml"
    result = rgc("export", str(inputs["design"]), "-o", str(out))
    assert result.exit_code == 0, result.output
    assert out.read_text().rstrip().endswith("</mujoco>")
    assert [p.name for p in tmp_path.iterdir()] == ["robot.xml"]


def test_a_failed_write_leaves_the_old_file_as_it_was(tmp_path: Path) -> None:
    target = tmp_path / "result.json"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_output(target, "-o") as temp:
        temp.write_text("half")
        raise RuntimeError("the writer failed")
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["result.json"]


def test_an_os_error_while_writing_is_one_sentence(tmp_path: Path) -> None:
    target = tmp_path / "result.json"
    with pytest.raises(ConfigError, match=r"-o .*result.json: writing failed \(disk quota"):
        with atomic_output(target, "-o"):
            raise OSError(122, "Disk quota exceeded")
    assert not target.exists() and list(tmp_path.iterdir()) == []


def test_replacing_a_file_keeps_its_permissions(tmp_path: Path) -> None:
    target = tmp_path / "private.json"
    target.write_text("old")
    target.chmod(0o600)
    write_text(target, "new", "-o")
    assert target.read_text() == "new" and target.stat().st_mode & 0o777 == 0o600


def test_a_read_only_file_is_refused(tmp_path: Path) -> None:
    import os

    if os.geteuid() == 0:
        pytest.skip("root may write read-only files")
    target = tmp_path / "locked.json"
    target.write_text("old")
    target.chmod(0o400)
    with pytest.raises(ConfigError, match="read-only"):
        check_output(target, "-o")


def test_fmt_rewrites_in_place_keeping_permissions_and_no_temporary_file(tmp_path: Path) -> None:
    source = tmp_path / "g.rg"
    source.write_text(
        "rg 1\ngrammar  g\nstart seed\nnode seed\nterminal node link\nrule grow: seed=>link\n"
    )
    source.chmod(0o640)
    result = rgc("fmt", str(source))
    assert result.exit_code == 0 and "reformatted" in result.output, result.output
    assert "grammar g\n" in source.read_text() and source.stat().st_mode & 0o777 == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["g.rg"]
