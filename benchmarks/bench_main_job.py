"""How often the main job (scripts/main-job.sh) ends with a walking robot, over seeds.

Runs the script once per seed with the existing .venv (``INSTALL=0``), each in its own output
folder, and prints one row per seed: the screen's best quick-profile reward, every finalist's
paper-profile reward, the chosen design's speed and reward, whether it walks (at least
``--walker`` m/s), and the run's wall and CPU time (the script and every process it waited
for: the search's workers, the evaluations, the renders). The last line counts the walkers.

Run: ``.venv/bin/python benchmarks/bench_main_job.py --seeds 0 1 2 3 4 [--jobs 1]
[--results DIR]``. ``--jobs N`` runs N seeds at once (each search already uses two workers,
so on two cores the wall times then say more about the load than about the job: compare CPU
times). A seed whose folder in ``--results`` already holds a finished run is read back, not
run again.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "scripts" / "main-job.sh"
SENTENCE = re.compile(r"^The best design .*\(reward (?P<reward>[\d.]+) with the ")


def _speed(text: str) -> float:
    match = re.search(r"^speed\s+([+-]?\d+\.\d+) m/s", text, re.MULTILINE)
    if match is None:
        raise ValueError("no speed line in the chosen design's evaluation")
    return float(match.group(1))


def _reward(text: str) -> float | None:
    match = re.search(r"^reward\s+(\d+\.\d+)\s+\(valid\)", text, re.MULTILINE)
    return float(match.group(1)) if match else None


def run_seed(seed: int, results: Path, env_extra: dict[str, str]) -> dict:
    """One main job, or the summary a finished one left in its folder."""
    out = results / f"seed-{seed}"
    summary_path = out / "summary.json"
    if summary_path.exists():
        return json.loads(summary_path.read_text())
    out.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "INSTALL": "0", "SEED": str(seed), "OUT": str(out), **env_extra}
    start = time.monotonic()
    with open(out / "log.txt", "w") as log:
        process = subprocess.Popen(["bash", str(SCRIPT)], env=env, stdout=log, stderr=log)
        _, status, usage = os.wait4(process.pid, 0)
    wall = time.monotonic() - start
    text = (out / "log.txt").read_text(errors="replace")
    lines = [line for line in text.splitlines() if SENTENCE.match(line)]
    if os.waitstatus_to_exitcode(status) != 0 or not lines:
        raise RuntimeError(f"seed {seed}: the main job failed; see {out / 'log.txt'}")
    screen = re.search(r"best reward (\d+\.\d+)", text)
    finalists = sorted((out / "finalists").glob("*.txt"))
    best_eval = (out / "best-eval.txt").read_text()
    summary = {
        "seed": seed,
        "screen_best": float(screen.group(1)) if screen else None,
        "finalists": [_reward(p.read_text()) for p in finalists],
        "speed": _speed(best_eval),
        "reward": _reward(best_eval),
        "sentence": lines[-1],
        "wall_s": wall,
        "cpu_s": usage.ru_utime + usage.ru_stime,
    }
    summary_path.write_text(json.dumps(summary, indent=1))
    return summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--jobs", type=int, default=1, help="seeds run at once")
    parser.add_argument("--results", type=Path, default=Path("bench-main-job"))
    parser.add_argument("--walker", type=float, default=0.2, help="m/s that count as walking")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="VAR=VALUE",
        help="an environment setting of the script (ITERATIONS=40, FINALISTS=2, ...)",
    )
    args = parser.parse_args()
    env_extra = dict(item.split("=", 1) for item in args.set)
    with ThreadPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(lambda s: run_seed(s, args.results, env_extra), args.seeds))
    print(f"load average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print(
        "| seed | screen best (quick) | finalists (paper) | speed m/s | reward | walks "
        "| wall s | CPU s |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        finalists = " / ".join("invalid" if x is None else f"{x:.3f}" for x in r["finalists"])
        walks = "yes" if r["speed"] >= args.walker else "no"
        screen = "-" if r["screen_best"] is None else f"{r['screen_best']:.3f}"
        print(
            f"| {r['seed']} | {screen} | {finalists} | {r['speed']:+.3f} | {r['reward']:.3f} "
            f"| {walks} | {r['wall_s']:.0f} | {r['cpu_s']:.0f} |"
        )
    walkers = sum(r["speed"] >= args.walker for r in rows)
    print(f"{walkers} of {len(rows)} seeds end with a walker (>= {args.walker} m/s)")
    sys.exit(0)


if __name__ == "__main__":
    main()
