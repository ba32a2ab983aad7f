#!/usr/bin/env bash
# The v0.3 training datasets of issue 14: 10,000 samples per task (the paper's size), hybrid
# sampler, seed 0. screw: version 3.1.0 with the side sampler (random 0.5, side 0.25, heuristic
# 0.25; docs/design.md "A side sampler in the data"); push, pull, pickup: version 3.0.0 (random 0.5,
# heuristic 0.5: their data already holds the supports whose label depends on the motion's sign).
# Rerunning resumes each dataset where it stopped (the chunks already written are kept) and ends
# with the same sha256 whatever was interrupted.
# Usage: bash scripts/generate_v03_datasets.sh [WORKERS] [TASK ...]   (log: runs/logs/generate-v03.log)
set -euo pipefail
cd "$(dirname "$0")/.."
WORKERS=${1:-2}
shift || true
TASKS=${*:-screw push pull pickup}
mkdir -p runs/logs
for task in $TASKS; do
  case "$task" in
    screw) version=3.1.0 side=0.25 ;;
    *) version=3.0.0 side=0 ;;
  esac
  echo "== $(date -u +%FT%TZ) $task $version (side weight $side)" >> runs/logs/generate-v03.log
  .venv/bin/a3d-bench generate --task "$task" --split train --samples 10000 --sampler hybrid \
    --random-weight 0.5 --side-weight "$side" --seed 0 --version "$version" --workers "$WORKERS" --quiet \
    >> runs/logs/generate-v03.log 2>&1
done
echo "== $(date -u +%FT%TZ) done" >> runs/logs/generate-v03.log
