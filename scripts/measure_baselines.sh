#!/usr/bin/env bash
# Measures the baseline table (docs/results.md): none, random, heuristic at EPISODES and the
# oracle at ORACLE_EPISODES per task x split, one round, seed 0.
# Usage: scripts/measure_baselines.sh OUT TASK...
#   METHODS="none random heuristic oracle oracle-blind"  SPLITS="train test"  EPISODES=100  ORACLE_EPISODES=20
#   SET="key=value"  a task-config override for every cell (e.g. tool_arm_collisions=true)
# Resumable: a cell whose summary.json exists is skipped.
set -euo pipefail
out=$1; shift
episodes=${EPISODES:-100}
oracle_episodes=${ORACLE_EPISODES:-20}
methods=${METHODS:-"none random heuristic oracle"}
splits=${SPLITS:-"train"}  # never test: the test tier is locked (a final run only)
extra=()
[ -n "${SET:-}" ] && extra=(--set "$SET")
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
for task in "$@"; do
  for split in $splits; do
    for method in $methods; do
      dir="$out/$task-$split-$method"
      [ -f "$dir/summary.json" ] && continue
      n=$episodes; case $method in oracle*) n=$oracle_episodes;; esac  # oracle and oracle-blind
      .venv/bin/a3d-bench evaluate --method "$method" --task "$task" --split "$split" \
        --episodes "$n" --rounds 1 --seed 0 --out "$dir" --resume --quiet "${extra[@]}"
    done
  done
done
