#!/usr/bin/env bash
# The v0.3 training datasets of issue 14: 10,000 samples per task (the paper's size), hybrid
# sampler (random 0.5, side 0.25, heuristic 0.25), seed 0, version 3.1.0. Rerunning resumes each
# dataset where it stopped (the chunks already written are kept) and ends with the same sha256
# whatever was interrupted. The 3.0.0 datasets (no side sampler): VERSION=3.0.0 SIDE=0.
# Usage: bash scripts/generate_v03_datasets.sh [WORKERS] [TASK ...]   (log: runs/logs/generate-v03.log)
set -euo pipefail
cd "$(dirname "$0")/.."
WORKERS=${1:-2}
shift || true
TASKS=${*:-screw push pull pickup}
VERSION=${VERSION:-3.1.0}
SIDE=${SIDE:-0.25}
mkdir -p runs/logs
for task in $TASKS; do
  echo "== $(date -u +%FT%TZ) $task $VERSION (side weight $SIDE)" >> runs/logs/generate-v03.log
  .venv/bin/a3d-bench generate --task "$task" --split train --samples 10000 --sampler hybrid \
    --random-weight 0.5 --side-weight "$SIDE" --seed 0 --version "$VERSION" --workers "$WORKERS" --quiet \
    >> runs/logs/generate-v03.log 2>&1
done
echo "== $(date -u +%FT%TZ) done" >> runs/logs/generate-v03.log
