#!/usr/bin/env bash
# Benchmark 1.0's calibration cells (issue 54 items 6 and 9, issue 55 item 7) on the train and
# validation tiers only (the test tier is locked): none, random, heuristic and heuristic-adaptive at
# the protocol (3 rounds x 100 episodes, base seed 0), then oracle and oracle-blind at 1 round x 100.
# Into leaderboard/v1.0/cells (OUT), resumable cell by cell (a finished cell is skipped, an
# unfinished one resumes, a stale one is replaced by a fresh run with RERUN_STALE=1: its old results
# move to OUT/.replaced/): run it again after an interruption.
# Usage: scripts/calibrate_v10.sh [OUT]   (WORKERS=2 cells at once, one core each;
#        TASKS=screw,push,pull,pickup and METHODS="baselines oracle oracle-blind" to do a part)
set -euo pipefail
out=${1:-leaderboard/v1.0/cells}
workers=${WORKERS:-2}
tasks=${TASKS:-screw,push,pull,pickup}
parts=${METHODS:-"baselines oracle oracle-blind"}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
bench=(.venv/bin/a3d-bench benchmark --out "$out" --tasks "$tasks" --splits train,validation
       --seed 0 --workers "$workers" --quiet)
[ "${RERUN_STALE:-0}" = 1 ] && bench+=(--rerun-stale)
for part in $parts; do
  case $part in
    baselines) "${bench[@]}" --methods none,random,heuristic,heuristic-adaptive --episodes 100 --rounds 3 ;;
    oracle|oracle-blind) "${bench[@]}" --methods "$part" --episodes 100 --rounds 1 ;;
    *) echo "unknown part $part; valid: baselines oracle oracle-blind" >&2; exit 2 ;;
  esac
done
