#!/usr/bin/env bash
# Benchmark 1.0's learned models (issue 56 item 2) on the 5.0.0 training sets (scripts/generate_v10_datasets.sh):
# A3D --steps 1500,1000,600 --seed 0 and DP3 --steps 3000 --seed 0, benchmark 0.4's shipped recipes
# carried over as the first candidates (each later change is a selection on validation:
# `a3d-bench select`, docs/protocol.md "Selection"). Each run resumes from its last.pt (a killed
# run ends with the same weights as an uninterrupted one); a finished run (model.pt) is skipped.
# The log line of each run says its wall time and threads: core-hours = wall x threads.
# Usage: bash scripts/train_v10_models.sh THREADS METHOD TASK [TASK ...]   (METHOD: a3d | dp3)
#        (runs under runs/v10/METHOD-TASK/, log runs/logs/train-v10-METHOD.log; DEVICE=cuda to train on a GPU)
set -euo pipefail
cd "$(dirname "$0")/.."
THREADS=${1:?threads}
METHOD=${2:?a3d or dp3}
shift 2
VERSION=5.0.0
mkdir -p runs/logs runs/v10
log=runs/logs/train-v10-$METHOD.log
case "$METHOD" in
  a3d) steps=1500,1000,600 ;;
  dp3) steps=3000 ;;
  *) echo "METHOD must be a3d or dp3, got $METHOD" >&2; exit 2 ;;
esac
for task in "$@"; do
  data=datasets/a3d-$task-train/$VERSION
  run=runs/v10/$METHOD-$task
  [ -f "$data/data.h5" ] && [ -f "$data/manifest.json" ] || { echo "no finished dataset at $data (run scripts/generate_v10_datasets.sh)" >&2; exit 2; }
  if [ -f "$run/model.pt" ]; then echo "== $(date -u +%FT%TZ) $METHOD $task: $run/model.pt exists, skipped" >> "$log"; continue; fi
  echo "== $(date -u +%FT%TZ) $METHOD $task $VERSION ($THREADS threads, ${DEVICE:-cpu})" >> "$log"
  start=$(date +%s)
  .venv/bin/a3d-bench train --method "$METHOD" --dataset "$data" --out "$run" \
    --steps "$steps" --seed 0 --threads "$THREADS" --device "${DEVICE:-cpu}" --quiet >> "$log" 2>&1
  echo "== $(date -u +%FT%TZ) $METHOD $task done: $(( $(date +%s) - start )) s wall x $THREADS threads (this run's part)" >> "$log"
done
echo "== $(date -u +%FT%TZ) done" >> "$log"
