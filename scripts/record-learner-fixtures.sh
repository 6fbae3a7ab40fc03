#!/usr/bin/env bash
# Records the learner fixtures of tests/data/learner-fixtures/learners.jsonl: every one of the
# 19 learners of `mdplab learn` on small problems with fixed seeds, a few runs of several
# episodes each, in `--format json`, keeping only what a seed determines (per-episode mean
# returns and lengths, truncated episodes, final V and Q, greedy actions) and dropping timing,
# thread counts and text. tests/cli/test_learner_fixtures_cli.cpp reruns each command with the
# binary under test and requires the same numbers bit for bit, so that a change to the
# learners' code that changes what a seed gives is seen.
#
# How the checked-in file was recorded (2026-12-17, before the learners were given their
# per-step interface start/act/observe/end):
#   the mdplab binary of commit 0512f2f ("Classic experiments take their result's name and
#   title from their ExperimentInfo"), a Release build of main at that commit, copied to
#   /work/baseline/mdplab, then
#     scripts/record-learner-fixtures.sh /work/baseline/mdplab
#
# Usage: scripts/record-learner-fixtures.sh [MDPLAB] [OUTPUT]
#   MDPLAB  the binary to record with (default build/release/apps/mdplab/mdplab)
#   OUTPUT  the file to write (default tests/data/learner-fixtures/learners.jsonl)
# Rerun it only when a change of results is intended, and say why in the commit.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${1:-$here/build/release/apps/mdplab/mdplab}"
out="${2:-$here/tests/data/learner-fixtures/learners.jsonl}"
[[ -x "$exe" ]] || { echo "no mdplab binary at $exe" >&2; exit 1; }

prediction="mc-first-visit mc-every-visit mc-constant-alpha td0 td-n offline-lambda-return
            td-lambda true-online-td-lambda"
td_prediction="td0 td-n td-lambda true-online-td-lambda"
control="mc-es mc-on-policy mc-off-policy sarsa expected-sarsa q-learning double-q sarsa-n
         sarsa-lambda q-lambda dyna-q"
td_control="sarsa expected-sarsa q-learning double-q sarsa-n sarsa-lambda q-lambda dyna-q"

commands=()
add() { commands+=("learn $* --no-reference --threads 1 --format json"); }

# Prediction: a Markov reward process, a gridworld under the uniform policy (one draw per
# step), and cliff walking cut after 25 steps (the truncated tails bootstrap).
for a in $prediction; do
  add "--problem random-walk --algo $a --episodes 10 --runs 3 --seed 7"
  add "--problem gridworld:map=sb-4.1 --algo $a --episodes 6 --runs 2 --seed 11"
done
for a in td0 mc-constant-alpha td-n offline-lambda-return td-lambda true-online-td-lambda; do
  add "--problem cliff-walk --algo $a --episodes 4 --runs 2 --seed 3 --max-episode-steps 25"
done
# Prediction on a continuing task, in steps, cut into episodes.
for a in $td_prediction; do
  add "--problem recycling-robot --algo $a --steps 300 --runs 2 --seed 5 --max-episode-steps 40"
done
# Control: the 4x4 gridworld, and cliff walking with episodes cut at 60 steps.
for a in $control; do
  add "--problem gridworld:map=sb-4.1 --algo $a --episodes 8 --runs 2 --seed 13 --max-episode-steps 60"
  add "--problem cliff-walk --algo $a --episodes 5 --runs 2 --seed 17 --max-episode-steps 60"
done
# Control on a continuing task, in steps.
for a in $td_control; do
  add "--problem recycling-robot --algo $a --steps 400 --runs 2 --seed 19 --max-episode-steps 50"
done
# The parameters' other branches: softmax, count-based step sizes and schedules, replacing
# traces, optimistic initial values, other n and λ, a deterministic policy, Dyna-Q's sample
# model, and the maximisation-bias task.
add "--problem gridworld:map=sb-4.1 --algo sarsa --exploration softmax --temperature 0.5 --episodes 6 --runs 2 --seed 23"
add "--problem gridworld:map=sb-4.1 --algo expected-sarsa --exploration softmax --temperature glie:b=5,floor=0.1 --episodes 6 --runs 2 --seed 23"
add "--problem gridworld:map=sb-4.1 --algo q-learning --alpha 1/n --epsilon glie:b=10 --episodes 6 --runs 2 --seed 29"
add "--problem gridworld:map=sb-4.1 --algo mc-off-policy --exploration softmax --temperature 2 --episodes 6 --runs 2 --seed 29"
add "--problem gridworld:map=sb-4.1 --algo q-learning --initial-value 5 --episodes 6 --runs 2 --seed 31"
add "--problem cliff-walk --algo sarsa-lambda --trace replacing --lambda 0.5 --alpha 1/n --episodes 5 --runs 2 --seed 37 --max-episode-steps 60"
add "--problem cliff-walk --algo q-lambda --trace replacing --epsilon linear:from=0.5,to=0.05,over=4 --episodes 5 --runs 2 --seed 37 --max-episode-steps 60"
add "--problem random-walk --algo td-lambda --trace replacing --lambda 0.5 --alpha 1/n --episodes 10 --runs 2 --seed 41"
add "--problem random-walk --algo td-n --n 1 --episodes 10 --runs 2 --seed 41"
add "--problem random-walk --algo offline-lambda-return --lambda 1 --episodes 10 --runs 2 --seed 41"
add "--problem random-walk --algo true-online-td-lambda --lambda 0.3 --alpha 0.2 --episodes 10 --runs 2 --seed 41"
add "--problem cliff-walk --algo td-n --n 8 --policy first --episodes 3 --runs 2 --seed 43 --max-episode-steps 20"
add "--problem cliff-walk --algo sarsa-n --n 8 --episodes 5 --runs 2 --seed 43 --max-episode-steps 60"
add "--problem recycling-robot --algo dyna-q --dyna-model sample --planning 3 --steps 400 --runs 2 --seed 47 --max-episode-steps 50"
add "--problem recycling-robot --algo sarsa --steps 400 --runs 2 --seed 47 --epsilon glie:b=20"
add "--problem max-bias --algo double-q --episodes 20 --runs 3 --seed 53"
add "--problem max-bias --algo q-learning --episodes 20 --runs 3 --seed 53"
add "--problem max-bias --algo mc-off-policy --episodes 20 --runs 3 --seed 53"

tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
for c in "${commands[@]}"; do
  # shellcheck disable=SC2086
  "$exe" $c | python3 -c '
import json, sys
keep = ["algorithm", "model", "runs", "episodes", "steps", "episode_return_mean",
        "episode_length_mean", "truncated_episodes", "v", "q", "greedy_policy"]
d = json.load(sys.stdin)
args = sys.argv[1].split()
print(json.dumps({"args": args, "expect": {k: d[k] for k in keep if k in d}},
                 separators=(",", ":"), allow_nan=False))
' "$c" >> "$tmp"
done
mv "$tmp" "$out"
trap - EXIT
echo "recorded ${#commands[@]} commands into $out ($(wc -c < "$out") bytes) with $exe"
