#!/usr/bin/env bash
# The effect of each hidden parameter alone on a method (benchmark v0.3, docs/results.md): for every
# parameter of the task's prior, one cell with only that parameter drawn (`--set hidden=NAME`, the
# others nominal), plus `hidden=none` (all nominal) and `hidden=all`. One round, seed 0, train split.
# Usage: scripts/measure_hidden_effects.sh OUT TASK...   METHOD=heuristic EPISODES=100 SPLIT=train
# Resumable: a cell whose summary.json exists is skipped.
set -euo pipefail
out=$1; shift
method=${METHOD:-heuristic}
episodes=${EPISODES:-100}
split=${SPLIT:-train}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
for task in "$@"; do
  names=$(.venv/bin/python -c "from a3d_bench.tasks import ENV_CLASSES; print(' '.join(p.name for p in ENV_CLASSES['$task'].hidden_prior))")
  for hidden in none all $names; do
    dir="$out/$task-$split-$method-hidden-$hidden"
    [ -f "$dir/summary.json" ] && continue
    .venv/bin/a3d-bench evaluate --method "$method" --task "$task" --split "$split" --episodes "$episodes" \
      --rounds 1 --seed 0 --out "$dir" --resume --quiet --set "hidden=$hidden"
  done
done
