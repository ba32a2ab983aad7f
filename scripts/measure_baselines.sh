#!/usr/bin/env bash
# Measures the baseline table (docs/results.md): none, random, heuristic at 100 episodes and the
# oracle at ORACLE_EPISODES per task x split. Usage: scripts/measure_baselines.sh OUT TASK...
# Resumable: a cell whose summary.json exists is skipped.
set -euo pipefail
out=$1; shift
episodes=${EPISODES:-100}
oracle_episodes=${ORACLE_EPISODES:-20}
for task in "$@"; do
  for split in train test; do
    for method in none random heuristic oracle; do
      dir="$out/$task-$split-$method"
      [ -f "$dir/summary.json" ] && continue
      n=$episodes; [ "$method" = oracle ] && n=$oracle_episodes
      .venv/bin/a3d-bench evaluate --method "$method" --task "$task" --split "$split" \
        --episodes "$n" --rounds 1 --seed 0 --out "$dir" --quiet
    done
  done
done
