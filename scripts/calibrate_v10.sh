#!/usr/bin/env bash
# Benchmark 1.0's calibration cells (issue 54 items 6 and 9, issue 55 item 7) on the train and
# validation tiers only (the test tier is locked): none, random, heuristic and heuristic-adaptive at
# the protocol (3 rounds x 100 episodes, base seed 0), then oracle and oracle-blind at 1 round x 100.
# Into leaderboard/v1.0/cells (OUT), resumable cell by cell (a finished cell is skipped, an
# unfinished one resumes): run it again after an interruption.
# Usage: scripts/calibrate_v10.sh [OUT]   (WORKERS=2 cells at once, one core each)
set -euo pipefail
out=${1:-leaderboard/v1.0/cells}
workers=${WORKERS:-2}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
bench=(.venv/bin/a3d-bench benchmark --out "$out" --tasks screw,push,pull,pickup --splits train,validation
       --seed 0 --workers "$workers" --quiet)
"${bench[@]}" --methods none,random,heuristic,heuristic-adaptive --episodes 100 --rounds 3
"${bench[@]}" --methods oracle,oracle-blind --episodes 100 --rounds 1
