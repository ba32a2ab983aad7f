#!/usr/bin/env bash
# A3D and DP3 of the operation-frame issue (#37) on the 4.0.0 datasets (scripts/generate_frame_datasets.sh),
# the shipped recipes: A3D --steps 1500,1000,600 --seed 0 (no yaw augmentation: the operation frame
# turns with the scene), DP3 --steps 3000 --seed 0. Each run resumes from its last.pt (a killed run
# ends with the same weights as an uninterrupted one) and a finished one is recognised and skipped.
# Usage: bash scripts/train_frame_models.sh THREADS METHOD TASK [TASK ...]   (METHOD: a3d | dp3)
#        (runs under runs/frame/METHOD-TASK/, log runs/logs/train-frame-METHOD.log)
#        VERSION=4.1.0 bash scripts/train_frame_models.sh ...: another dataset version of
#        runs/regen/ (runs under runs/frame/METHOD-TASK-VERSION/)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/frame_runs.sh
THREADS=${1:?threads}
METHOD=${2:?a3d or dp3}
shift 2
mkdir -p runs/logs runs/frame
log=runs/logs/train-frame-$METHOD.log
case "$METHOD" in
  a3d) steps=1500,1000,600 ;;
  dp3) steps=3000 ;;
  *) echo "METHOD must be a3d or dp3, got $METHOD" >&2; exit 2 ;;
esac
for task in "$@"; do
  data=runs/regen/a3d-$task-train/$VERSION
  run=$(frame_run "$METHOD" "$task")
  [ -f "$data/manifest.json" ] || { echo "no finished dataset at $data (run scripts/generate_frame_datasets.sh)" >&2; exit 2; }
  echo "== $(date -u +%FT%TZ) $METHOD $task $VERSION ($THREADS threads)" >> "$log"
  .venv/bin/a3d-bench train --method "$METHOD" --dataset "$data" --out "$run" \
    --steps "$steps" --seed 0 --threads "$THREADS" --device cpu --quiet >> "$log" 2>&1
done
echo "== $(date -u +%FT%TZ) done" >> "$log"
