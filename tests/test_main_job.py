"""scripts/main-job.sh: screen, re-evaluate the finalists, show the fastest, say how fast.

The default tests run the script itself against a stand-in `rgc` (a shell script that logs
its arguments and prints what the real commands print), so they check the script's own
logic in milliseconds: what it searches, which finalist it picks, what it renders and the
sentence it ends with. The slow test runs the real script end to end on the tiny profile.
How often the real set-up ends with a walker is measured by benchmarks/bench_main_job.py.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "scripts" / "main-job.sh"

#: a stand-in for `rgc`: every call is logged; `best -k K` writes K (at most 3) finalists;
#: `eval` prints the real command's reward and speed lines, from $FAKE_EVALS (name=reward,speed)
FAKE_RGC = r"""#!/usr/bin/env bash
echo "$*" >> "$FAKE_LOG"
case "$1" in
  best)
    out=${@: -1}; mkdir -p "$out"; k=$4
    for name in best-01-aaa best-02-bbb best-03-ccc; do echo '{}' > "$out/$name.json"; done
    [ "$k" -lt 3 ] && rm "$out/best-03-ccc.json"
    [ "$k" -lt 2 ] && rm "$out/best-02-bbb.json"
    true ;;
  eval)
    name=$(basename "$2" .json)
    for arg in "$@"; do [ "${prev:-}" = -o ] && echo '{}' > "$arg"; prev=$arg; done
    entry=$(tr ' ' '\n' <<< "$FAKE_EVALS" | grep "^$name=" | cut -d= -f2)
    if [ "$entry" = invalid ]; then
      echo "reward      invalid: the design collides with itself at its start pose"
    else
      echo "reward      ${entry%,*}  (valid)"
      echo "speed       ${entry#*,} m/s forward  (reward 4.00 = standing still, ...)"
    fi
    echo "terrain     flat  profile paper  seed 0" ;;
esac
"""

SCALE = "4.00 = standing still, 6.00 = walking at 1 m/s"


def _run(tmp_path: Path, evals: str, **env: str) -> tuple[subprocess.CompletedProcess, list]:
    (tmp_path / "scripts").mkdir()
    shutil.copy(SCRIPT, tmp_path / "scripts" / "main-job.sh")
    rgc = tmp_path / ".venv" / "bin" / "rgc"
    rgc.parent.mkdir(parents=True)
    rgc.write_text(FAKE_RGC)
    rgc.chmod(0o755)
    log = tmp_path / "calls.txt"
    env = {
        **os.environ,
        "INSTALL": "0",
        "FAKE_LOG": str(log),
        "FAKE_EVALS": evals,
        **env,
    }
    done = subprocess.run(
        ["bash", str(tmp_path / "scripts" / "main-job.sh")],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    calls = log.read_text().splitlines() if log.exists() else []
    return done, calls


THREE = "best-01-aaa=4.3012,+0.150 best-02-bbb=4.8433,+0.421 best-03-ccc=invalid"
"""Three finalists: the second is the fastest, the third self-collides."""


def test_the_screen_is_a_random_search_of_the_legged_grammar_on_the_quick_profile(
    tmp_path: Path,
) -> None:
    done, calls = _run(tmp_path, THREE)
    assert done.returncode == 0, done.stderr
    (search,) = [c.split() for c in calls if c.startswith("search ")]
    assert search[1] == "legged"
    for option, value in [("--algo", "random"), ("--profile", "quick"), ("-n", "24")]:
        assert search[search.index(option) + 1] == value
    assert search[search.index("--seed") + 1] == "0"


def test_the_two_best_of_the_screen_are_re_evaluated_with_the_paper_profile(tmp_path: Path) -> None:
    done, calls = _run(tmp_path, THREE)
    assert done.returncode == 0, done.stderr
    evals = [c.split() for c in calls if c.startswith("eval ")]
    assert [Path(e[1]).name for e in evals] == ["best-01-aaa.json", "best-02-bbb.json"]
    assert all(e[e.index("--profile") + 1] == "paper" for e in evals)


def test_the_fastest_finalist_is_rendered_from_its_own_paper_evaluation(tmp_path: Path) -> None:
    done, calls = _run(tmp_path, THREE)
    assert done.returncode == 0, done.stderr
    (render,) = [c.split() for c in calls if c.startswith("render ")]
    assert render[1] == "out/best/best-02-bbb.json"
    assert render[render.index("--controls") + 1] == "out/finalists/best-02-bbb.result.json"
    assert {"--video", "--timelapse"} <= set(render)


@pytest.mark.parametrize(
    ("speed", "reward", "words"),
    [
        ("+0.421", "4.8433", "walks forward at 0.42 m/s (reward 4.84"),
        ("+0.081", "4.1602", "shuffles forward at 0.08 m/s (reward 4.16"),
        ("+0.003", "4.0059", "does not get going (0.00 m/s) (reward 4.01"),
        ("-0.120", "3.7612", "does not get going (-0.12 m/s) (reward 3.76"),
    ],
)
def test_the_last_line_says_how_fast_the_best_design_walks(
    tmp_path: Path, speed: str, reward: str, words: str
) -> None:
    done, _ = _run(
        tmp_path, f"best-01-aaa={reward},{speed} best-02-bbb=invalid best-03-ccc=invalid"
    )
    assert done.returncode == 0, done.stderr
    last = done.stdout.strip().splitlines()[-1]
    assert last == f"The best design {words} with the paper profile; {SCALE}).", last


def test_with_no_valid_finalist_the_job_fails_and_says_where_to_look(tmp_path: Path) -> None:
    evals = "best-01-aaa=invalid best-02-bbb=invalid best-03-ccc=invalid"
    done, calls = _run(tmp_path, evals)
    assert done.returncode == 1
    assert "No finalist gave a valid evaluation" in done.stderr
    assert not any(c.startswith("render ") for c in calls)


def test_seed_iterations_finalists_and_profiles_are_settings(tmp_path: Path) -> None:
    settings = {"SEED": "7", "ITERATIONS": "40", "PROFILE": "tiny", "FINAL_PROFILE": "quick"}
    done, calls = _run(tmp_path, THREE, FINALISTS="3", OUT="elsewhere", **settings)
    assert done.returncode == 0, done.stderr
    search = next(c.split() for c in calls if c.startswith("search "))
    assert search[search.index("--seed") + 1] == "7"
    assert search[search.index("-n") + 1] == "40"
    assert search[search.index("--profile") + 1] == "tiny"
    assert search[search.index("--store") + 1] == "elsewhere/run.sqlite"
    assert sum(c.startswith("eval ") for c in calls) == 3
    assert "with the quick profile" in done.stdout.strip().splitlines()[-1]


@pytest.mark.slow
def test_the_real_main_job_runs_end_to_end_on_the_tiny_profile(tmp_path: Path) -> None:
    (tmp_path / "scripts").mkdir()
    shutil.copy(SCRIPT, tmp_path / "scripts" / "main-job.sh")
    (tmp_path / ".venv").symlink_to(Path(sys.executable).parent.parent)
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    env.update(INSTALL="0", ITERATIONS="2", FINALISTS="2", PROFILE="tiny", FINAL_PROFILE="tiny")
    done = subprocess.run(
        ["bash", str(tmp_path / "scripts" / "main-job.sh")],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    out = tmp_path / "out"
    assert len(list((out / "finalists").glob("*.result.json"))) == 2
    for picture in ["best.png", "best.gif", "best-timelapse.png", "curve.png"]:
        assert (out / picture).stat().st_size > 0, picture
    last = done.stdout.strip().splitlines()[-1]
    pattern = (
        r"The best design (walks forward at|shuffles forward at|does not get going \()"
        r"[ -]?\d+\.\d\d m/s\)? \(reward \d\.\d\d with the tiny profile; "
        + re.escape(SCALE)
        + r"\)\."
    )
    assert re.fullmatch(pattern, last), last
