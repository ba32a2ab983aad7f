#!/usr/bin/env bash
# The training datasets of the operation-frame issue (#37): 10,000 samples per task, hybrid sampler
# with the face sampler (docs/design.md "The face sampler"), seed 0, version 4.0.0:
#   random 0.4, side 0.2, face 0.2, heuristic 0.2 (the rest); push and pull keep the random
#   source's 75 deg tilt of their 3.1.0 data, screw its 30 deg.
# pickup (benchmark 0.4, after the hidden-load issue #38): the same weights; the face sampler's
#   pick-up face is the rim band all around (near-side and far-side grasps), random tilt as 3.2.0's.
# pull-top (a3d-pull-train 4.1.0, after the second A3D pull diagnosis, docs/results.md): pull's 4.0.0
#   recipe with the face sampler's top band behind the front edge (--face-top-band 0.3).
# Rerunning resumes each dataset where it stopped (the chunks already written are kept) and ends
# with the same sha256 whatever was interrupted.
# Usage: bash scripts/generate_frame_datasets.sh [WORKERS] [TASK ...]
#        (data under runs/regen/, log runs/logs/generate-frame.log)
set -euo pipefail
cd "$(dirname "$0")/.."
WORKERS=${1:-2}
shift || true
TASKS=${*:-push pull screw}
mkdir -p runs/logs
for task in $TASKS; do
  case "$task" in
    push|pull) tilt=(--random-max-tilt 75.0); name=$task; version=4.0.0; extra=() ;;
    pull-top) tilt=(--random-max-tilt 75.0); name=pull; version=4.1.0; extra=(--face-top-band 0.3) ;;
    screw|pickup) tilt=(); name=$task; version=4.0.0; extra=() ;;
    *) echo "no frame-issue recipe for task $task (valid: push pull pull-top screw pickup)" >&2; exit 2 ;;
  esac
  echo "== $(date -u +%FT%TZ) $name $version" >> runs/logs/generate-frame.log
  .venv/bin/a3d-bench generate --task "$name" --split train --samples 10000 --sampler hybrid \
    --random-weight 0.4 --side-weight 0.2 --face-weight 0.2 "${tilt[@]}" "${extra[@]}" --seed 0 --version "$version" \
    --workers "$WORKERS" --out runs/regen --quiet >> runs/logs/generate-frame.log 2>&1
done
echo "== $(date -u +%FT%TZ) done" >> runs/logs/generate-frame.log
