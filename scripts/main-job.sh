#!/usr/bin/env bash
# The main job on a fresh machine: install rgdsl, search the `legged` grammar's designs for the
# one that walks fastest on flat ground, and show it walking. A few minutes on two cores.
#
#   1. screen: a random search of ITERATIONS designs with the cheap `quick` evaluator (-j 2);
#   2. re-evaluate the FINALISTS best of them with the paper's evaluator (`paper`), which
#      scores a walker properly (quick's short, noisy episodes rank designs, not measure them);
#   3. render the fastest finalist's walk (out/best.gif, and a time-lapse out/best-timelapse.png)
#      and end with one sentence: its speed in m/s and its reward.
#
# Why this set-up, and how often it ends with a walker over seeds: docs/search.md, "The main
# job". Settings (environment): SEED (0), ITERATIONS (24), FINALISTS (2), OUT (out),
# PROFILE (quick) and FINAL_PROFILE (paper), INSTALL=0 to use an existing .venv as it is.
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${SEED:-0}
out=${OUT:-out}
if [ "${INSTALL:-1}" != 0 ]; then
  python3 -m venv .venv
  .venv/bin/pip install -q .
fi
rgc=.venv/bin/rgc
mkdir -p "$out"
"$rgc" search legged --terrain flat --algo random -n "${ITERATIONS:-24}" -j 2 --profile "${PROFILE:-quick}" \
  --seed "$seed" --store "$out/run.sqlite"
"$rgc" best "$out/run.sqlite" -k "${FINALISTS:-2}" -o "$out/best"
"$rgc" plot "$out/run.sqlite" -o "$out/curve.png"
# The finalists once more, with the paper's evaluator; the fastest of them is the result.
mkdir -p "$out/finalists"
for design in "$out"/best/*.json; do
  name=$(basename "$design" .json)
  echo "re-evaluating $name with the ${FINAL_PROFILE:-paper} profile" >&2
  "$rgc" eval "$design" --terrain flat --profile "${FINAL_PROFILE:-paper}" -o "$out/finalists/$name.result.json" \
    >"$out/finalists/$name.txt"
done
# The best design, its walk and the sentence.
choice=$(for txt in "$out"/finalists/*.txt; do
  awk -v f="$txt" '$1 == "reward" && $3 == "(valid)" {print $2, f}' "$txt"
done | sort -g -r | head -n 1)
if [ -z "$choice" ]; then
  echo "No finalist gave a valid evaluation with the paper profile; see $out/finalists/." >&2
  exit 1
fi
txt=${choice#* }
name=$(basename "$txt" .txt)
best="$out/best/$name.json"
result="$out/finalists/$name.result.json"
cp "$txt" "$out/best-eval.txt"
"$rgc" inspect "$best"
"$rgc" render "$best" --controls "$result" -o "$out/best.png" --video "$out/best.gif" \
  --timelapse "$out/best-timelapse.png" || echo "(rendering skipped: no OpenGL backend)"
cat "$out/best-eval.txt"
echo "done: $out/best/ (design files), $out/finalists/ (their ${FINAL_PROFILE:-paper}-profile results)," \
  "$out/best.png, $out/best.gif and $out/best-timelapse.png (the fastest finalist)," \
  "$out/curve.png (search curve), $out/run.sqlite (every evaluation)"
awk -v profile="${FINAL_PROFILE:-paper}" '
  $1 == "reward" { reward = $2 }
  $1 == "speed" { speed = $2 + 0 }
  END {
    if (speed >= 0.2) verb = sprintf("walks forward at %.2f m/s", speed)
    else if (speed >= 0.05) verb = sprintf("shuffles forward at %.2f m/s", speed)
    else verb = sprintf("does not get going (%.2f m/s)", speed)
    printf "The best design %s (reward %.2f with the %s profile; 4.00 = standing still, 6.00 = walking at 1 m/s).\n", verb, reward, profile
  }' "$out/best-eval.txt"
