#!/usr/bin/env bash
# Model selection for the operation-frame retrains (issue 37), the rule fixed before measuring (as for
# every shipped A3D since issue 14): on base seed 1000 (disjoint from the table's base seed 0), 100
# episodes per split, 1 round, the candidate (runs/frame/a3d-TASK/model.pt, method a3d) and the
# shipped world-frame model (a3d-world-frame) on the same seeds; the candidate ships if the mean of
# its train and test success is higher. Paired comparison: `a3d-bench compare --runs
# runs/select/TASK/candidate --against runs/select/TASK/world`. Resumable (finished cells are kept).
# Usage: bash scripts/select_frame_model.sh TASK [WORKERS]
set -euo pipefail
cd "$(dirname "$0")/.."
TASK=${1:?task}
WORKERS=${2:-2}
CKPT=runs/frame/a3d-$TASK/model.pt
[ -f "$CKPT" ] || { echo "no finished candidate at $CKPT (scripts/train_frame_models.sh)" >&2; exit 2; }
export OMP_NUM_THREADS=1
run() {  # method out extra...
  local m=$1 out=$2; shift 2
  for split in train test; do
    d=$out/$TASK-$split-$m
    [ -f "$d/summary.json" ] && continue
    .venv/bin/a3d-bench evaluate --method "$m" --task "$TASK" --split "$split" --episodes 100 --rounds 1 \
      --seed 1000 --out "$d" --resume --quiet "$@" &
    while [ "$(jobs -rp | wc -l)" -ge "$WORKERS" ]; do sleep 5; done
  done
}
run a3d runs/select/$TASK/candidate --method-arg "checkpoint=$CKPT"
run a3d-world-frame runs/select/$TASK/world
wait
.venv/bin/a3d-bench compare --runs "runs/select/$TASK/candidate" --against "runs/select/$TASK/world" \
  --out "runs/select/$TASK/compare.md"
