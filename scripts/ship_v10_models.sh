#!/usr/bin/env bash
# Ship benchmark 1.0's trained models (issue 56): copy each finished run's weights
# (runs/v10/METHOD-TASK/model.pt, scripts/train_v10_models.sh) to assets/checkpoints/METHOD-TASK.pt,
# the file `a3d` / `dp3` (and the A3D ablations) load by default, and write its card beside it
# (scripts/checkpoint_card.py: dataset, command, measured core-hours, sha256). Commit both before
# the test tier's final run: the ledger records the code commit and each task's checkpoint sha256.
# A shipped file that already holds the same weights is left as it is; other weights are replaced
# only with REPLACE=1 (a shipped checkpoint changes every cell made with it).
# Usage: bash scripts/ship_v10_models.sh METHOD TASK [TASK ...]   (METHOD: a3d | dp3)
set -euo pipefail
cd "$(dirname "$0")/.."
METHOD=${1:?a3d or dp3}
shift
case "$METHOD" in a3d|dp3) ;; *) echo "METHOD must be a3d or dp3, got $METHOD" >&2; exit 2 ;; esac
[ $# -ge 1 ] || { echo "usage: $0 METHOD TASK [TASK ...]  (screw push pull pickup)" >&2; exit 2; }
mkdir -p assets/checkpoints
for task in "$@"; do
  case $task in screw|push|pull|pickup) ;; *) echo "unknown task $task; valid: screw push pull pickup" >&2; exit 2 ;; esac
  run=runs/v10/$METHOD-$task
  dst=assets/checkpoints/$METHOD-$task.pt
  [ -f "$run/model.pt" ] || { echo "no finished $METHOD run at $run (bash scripts/train_v10_models.sh 2 $METHOD $task)" >&2; exit 2; }
  if [ -f "$dst" ]; then
    if cmp -s "$run/model.pt" "$dst"; then echo "$dst: already these weights"; continue; fi
    [ "${REPLACE:-0}" = 1 ] || { echo "$dst holds other weights; REPLACE=1 to replace them" >&2; exit 2; }
  fi
  cp "$run/model.pt" "$dst.tmp" && mv "$dst.tmp" "$dst"
  .venv/bin/python scripts/checkpoint_card.py "$dst" "$run"
  echo "$dst: shipped from $run ($(sha256sum "$dst" | cut -c1-16)...)"
done
