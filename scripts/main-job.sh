#!/usr/bin/env bash
# The main job on a fresh machine: install rgdsl, run a small Graph Heuristic Search on flat
# ground with the quick evaluator profile, and write what it found to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/pip install -q .
mkdir -p out
.venv/bin/rgc search standard --terrain flat --algo ghs -n "${ITERATIONS:-24}" --profile quick \
  --seed 0 --store out/run.sqlite
.venv/bin/rgc best out/run.sqlite -k 3 -o out/best
.venv/bin/rgc plot out/run.sqlite -o out/curve.png
best=$(ls out/best/*.json | head -n 1)
.venv/bin/rgc inspect "$best"
.venv/bin/rgc render "$best" --terrain flat -o out/best.png || echo "(rendering skipped: no OpenGL backend)"
# The best design once more, with a video of its walk (without OpenGL: the numbers only).
.venv/bin/rgc eval "$best" --terrain flat --profile quick --video out/best.gif >out/best-eval.txt \
  || .venv/bin/rgc eval "$best" --terrain flat --profile quick >out/best-eval.txt
cat out/best-eval.txt
echo "done: out/best/ (design files), out/best.png and out/best.gif (the best design), out/curve.png (search curve), out/run.sqlite (every evaluation)"
reward=$(awk '$1 == "reward" {print $2}' out/best-eval.txt)
speed=$(awk '$1 == "speed" {print $2}' out/best-eval.txt)
echo "The best design moves at ${speed} m/s (reward ${reward}; 4.00 = standing still, 6.00 = walking at 1 m/s)."
