#!/usr/bin/env bash
# Model selection for the operation-frame retrains (issue 37), the rule fixed before measuring (as for
# every shipped A3D since issue 14): on base seed 1000 (disjoint from the table's base seed 0), 100
# episodes per split, 1 round, the candidate (train_frame_models.sh's runs/frame/METHOD-TASK[-VERSION]/model.pt)
# and the shipped model on the same seeds; the candidate ships if the mean of its train and test success is higher.
# A3D's shipped model is the world-frame one (method a3d-world-frame, assets/checkpoints/world-frame/);
# DP3's is the checkpoint the `dp3` method loads by default (assets/checkpoints/dp3-TASK.pt), so select
# before shipping.
# Cells: runs/select/cells/MODEL-TASK-SHA/TASK-SPLIT-MODEL/, one folder per checkpoint's content (the first
# 12 hex digits of its sha256): a selection reuses the cells of a checkpoint measured before (the same
# weights on the same seeds) and can never compare against the cells of another one. Every cell goes
# through `evaluate --resume` (a finished one is only re-summarised; one made by another method revision
# is refused). Paired comparison: runs/select/TASK[-dp3][-VERSION]/compare.md (`a3d-bench compare`).
# Usage: bash scripts/select_frame_model.sh TASK [WORKERS] [METHOD]   (METHOD: a3d (default) | dp3)
#        VERSION=4.1.0 ...: the candidate trained on that dataset version
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/frame_runs.sh
TASK=${1:?task}
WORKERS=${2:-2}
METHOD=${3:-a3d}
case "$METHOD" in
  a3d) shipped=a3d-world-frame; shipped_ckpt=assets/checkpoints/world-frame/a3d-$TASK.pt; sel=runs/select/$TASK ;;
  dp3) shipped=dp3; shipped_ckpt=assets/checkpoints/dp3-$TASK.pt; sel=runs/select/$TASK-dp3 ;;
  *) echo "METHOD must be a3d or dp3, got $METHOD" >&2; exit 2 ;;
esac
[ "$VERSION" = 4.0.0 ] || sel=$sel-$VERSION
CKPT=$(frame_run "$METHOD" "$TASK")/model.pt
[ -f "$CKPT" ] || { echo "no finished candidate at $CKPT (scripts/train_frame_models.sh)" >&2; exit 2; }
[ -f "$shipped_ckpt" ] || { echo "no shipped $shipped checkpoint at $shipped_ckpt" >&2; exit 2; }
export OMP_NUM_THREADS=1
cells_of() {  # model checkpoint: the folder of that checkpoint's cells
  echo "runs/select/cells/$1-$TASK-$(sha256sum "$2" | cut -c1-12)"
}
pids=()
start() {  # model checkpoint folder: starts the cells' missing episodes, WORKERS evaluations at a time
  for split in train test; do
    while [ "$(jobs -rp | wc -l)" -ge "$WORKERS" ]; do sleep 5; done
    .venv/bin/a3d-bench evaluate --method "$1" --task "$TASK" --split "$split" --episodes 100 --rounds 1 \
      --seed 1000 --out "$3/$TASK-$split-$1" --resume --quiet --method-arg "checkpoint=$2" &
    pids+=($!)
  done
}
candidate=$(cells_of "$METHOD" "$CKPT")
shipped_cells=$(cells_of "$shipped" "$shipped_ckpt")
start "$METHOD" "$CKPT" "$candidate"
start "$shipped" "$shipped_ckpt" "$shipped_cells"
failed=0
for p in "${pids[@]}"; do wait "$p" || failed=1; done
[ "$failed" = 0 ] || { echo "an evaluation failed: nothing compared (see its message above)" >&2; exit 1; }
mkdir -p "$sel"
.venv/bin/a3d-bench compare --runs "$candidate" --against "$shipped_cells" --out "$sel/compare.md"
echo "candidate cells $candidate, shipped cells $shipped_cells, comparison $sel/compare.md"
