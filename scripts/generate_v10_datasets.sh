#!/usr/bin/env bash
# Benchmark 1.0's training datasets (issue 56 item 1): 10,000 samples per task from the TRAIN tier of
# catalog 2.0.0, seed 0, version 5.0.0, into datasets/a3d-TASK-train/5.0.0/ (data.h5 is not committed;
# the card and the manifest, with every episode's digest, are).
# The recipe is benchmark 0.4's carried over as the first candidate, not a settled choice (docs/protocol.md
# "Selection": a recipe is decided on the validation tier by `a3d-bench select`, with the models trained on it):
#   hybrid sampler, random 0.4, side 0.2, face 0.2, heuristic the rest (0.2);
#   push and pull: the random source's tilt up to 75 deg; pull: the face sampler's top band 0.3 (4.1.0's).
# Rerunning resumes each dataset where it stopped (finished chunks are kept) and ends with the same sha256
# whatever was interrupted; a finished dataset is skipped.
# Usage: bash scripts/generate_v10_datasets.sh [WORKERS] [TASK ...]   (log: runs/logs/generate-v10.log)
set -euo pipefail
cd "$(dirname "$0")/.."
WORKERS=${1:-2}
shift || true
TASKS=${*:-screw push pull pickup}
VERSION=5.0.0
mkdir -p runs/logs
for task in $TASKS; do
  case "$task" in
    screw|pickup) extra=() ;;
    push) extra=(--random-max-tilt 75.0) ;;
    pull) extra=(--random-max-tilt 75.0 --face-top-band 0.3) ;;
    *) echo "no benchmark-1.0 recipe for task $task (valid: screw push pull pickup)" >&2; exit 2 ;;
  esac
  d=datasets/a3d-$task-train/$VERSION
  if [ -f "$d/data.h5" ] && [ -f "$d/manifest.json" ] &&
     [ "$(sha256sum "$d/data.h5" | cut -d' ' -f1)" = "$(.venv/bin/python -c 'import json,sys; print(json.load(open(sys.argv[1]))["sha256"])' "$d/manifest.json")" ]; then
    echo "== $(date -u +%FT%TZ) a3d-$task-train $VERSION already made (data.h5 matches its manifest)" >> runs/logs/generate-v10.log; continue
  fi
  echo "== $(date -u +%FT%TZ) a3d-$task-train $VERSION" >> runs/logs/generate-v10.log
  start=$(date +%s)
  .venv/bin/a3d-bench generate --task "$task" --split train --samples 10000 --sampler hybrid \
    --random-weight 0.4 --side-weight 0.2 --face-weight 0.2 ${extra[@]+"${extra[@]}"} --seed 0 --version "$VERSION" \
    --workers "$WORKERS" --out datasets --quiet >> runs/logs/generate-v10.log 2>&1
  echo "== $(date -u +%FT%TZ) a3d-$task-train $VERSION done in $(( $(date +%s) - start )) s on $WORKERS workers" >> runs/logs/generate-v10.log
done
echo "== $(date -u +%FT%TZ) all done" >> runs/logs/generate-v10.log
