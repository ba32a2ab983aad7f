#!/usr/bin/env bash
# Model selection for the operation-frame retrains (issue 37), the rule fixed before measuring (as for
# every shipped A3D since issue 14): on base seed 1000 (disjoint from the table's base seed 0), 100
# episodes per split, 1 round, the candidate (runs/frame/METHOD-TASK/model.pt) and the shipped model
# on the same seeds; the candidate ships if the mean of its train and test success is higher.
# A3D's shipped model is the world-frame one (method a3d-world-frame); DP3's is the checkpoint
# the `dp3` method loads by default (assets/checkpoints/dp3-TASK.pt), so select before shipping.
# Cells: runs/select/TASK[-dp3][-VERSION]/candidate/ and .../shipped/ (the shipped model's, the same for
# every VERSION for A3D, whose world-frame checkpoints never change: an earlier selection's cells are
# reused when present; DP3's shipped checkpoint is the last one shipped, so its cells are re-run). Paired comparison:
# .../compare.md (`a3d-bench compare`). Resumable (finished cells are kept).
# Usage: bash scripts/select_frame_model.sh TASK [WORKERS] [METHOD]   (METHOD: a3d (default) | dp3)
#        VERSION=4.1.0 ...: the candidate trained on that dataset version (train_frame_models.sh's
#        runs/frame/METHOD-TASK-VERSION/), its cells under runs/select/TASK[-dp3]-VERSION/
set -euo pipefail
cd "$(dirname "$0")/.."
TASK=${1:?task}
WORKERS=${2:-2}
METHOD=${3:-a3d}
case "$METHOD" in
  a3d) shipped=a3d-world-frame; sel=runs/select/$TASK ;;
  dp3) shipped=dp3; sel=runs/select/$TASK-dp3 ;;
  *) echo "METHOD must be a3d or dp3, got $METHOD" >&2; exit 2 ;;
esac
VERSION=${VERSION:-4.0.0}
CKPT=runs/frame/$METHOD-$TASK/model.pt
if [ "$VERSION" != 4.0.0 ]; then CKPT=runs/frame/$METHOD-$TASK-$VERSION/model.pt; sel=$sel-$VERSION; fi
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
run "$METHOD" "$sel/candidate" --method-arg "checkpoint=$CKPT"
base_sel=${sel%-"$VERSION"}
if [ "$METHOD" = a3d ] && [ "$base_sel" != "$sel" ] && [ -d "$base_sel/shipped" ] && [ ! -e "$sel/shipped" ]; then
  mkdir -p "$sel" && ln -s "$(realpath "$base_sel/shipped")" "$sel/shipped"  # same model, same seeds
fi
run "$shipped" "$sel/shipped"
wait
.venv/bin/a3d-bench compare --runs "$sel/candidate" --against "$sel/shipped" --out "$sel/compare.md"
