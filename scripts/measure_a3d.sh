#!/usr/bin/env bash
# The screw comparison of issue #5: A3D, its ablations, heuristic and random on the same seeds.
# Resumable: a cell with summary.json is skipped. Usage: METHODS="random heuristic" bash scripts/measure_a3d.sh
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-runs/eval-screw}
EPISODES=${EPISODES:-100}
ROUNDS=${ROUNDS:-1}
METHODS=${METHODS:-"random heuristic a3d a3d-no-topk a3d-no-adapt"}
SPLITS=${SPLITS:-"train test"}
CHECKPOINT=${CHECKPOINT:-assets/checkpoints/a3d-screw.pt}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
for split in $SPLITS; do
  for m in $METHODS; do
    d="$OUT/screw-$split-$m"
    [ -f "$d/summary.json" ] && { echo "skip $d"; continue; }
    args=()
    case $m in a3d*) args=(--method-arg "checkpoint=$CHECKPOINT");; esac
    .venv/bin/a3d-bench evaluate --method "$m" --task screw --split "$split" --episodes "$EPISODES" \
      --rounds "$ROUNDS" --seed 0 --out "$d" --resume --quiet "${args[@]}"
  done
done
