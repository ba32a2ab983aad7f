#!/usr/bin/env bash
# Benchmark 1.0's selections on the validation tier (issue 56 item 3), by the one rule of
# docs/protocol.md "Selection" (`a3d-bench select`: base seed 2000, one round of 100 episodes per
# task, the same episodes for both; higher mean success wins, ties by first-attempt success, a tie
# on both keeps the incumbent). Each decision's cells, selection.md and selection.json go to
# leaderboard/v1.0/selections/NAME; a finished decision is re-read, an unfinished one resumes.
# The decisions, per task whose A3D run (runs/v10/a3d-TASK/model.pt, scripts/train_v10_models.sh)
# has finished:
#   shown-height (push and pull together, once both runs have finished: the shown height is one
#     setting of the A3D method, so one decision over both tasks' mean): the incumbent is A3D as 0.4
#     shipped it (bases shown at the training drawers' height, 0.20 m: methods/a3d.py
#     TRAINING_BASE_HEIGHT); the candidate shows them as observed (scale_to=0). Screw and pick-up
#     are shown as observed: nothing to decide. Each task binds its own checkpoint
#     (checkpoint=runs/v10/a3d-{task}/model.pt).
#   adaptation-TASK: a3d-no-adapt (the same checkpoint without the interaction context) as the
#     candidate against a3d: whether the context helps on validation, decided before the test
#     tier's final run says it again (the ablation row ships either way; a win for the candidate
#     is reported, not hidden).
# Usage: bash scripts/select_v10.sh TASK [TASK ...]   (WORKERS=2 cells at once)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: $0 TASK [TASK ...]  (screw push pull pickup)" >&2; exit 2; }
out=leaderboard/v1.0/selections
workers=${WORKERS:-2}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
select_one() {  # NAME TASK CANDIDATE INCUMBENT [extra args]
  local name=$1 task=$2 cand=$3 inc=$4; shift 4
  echo "== $(date -u +%FT%TZ) $name" >&2
  .venv/bin/a3d-bench select --tasks "$task" --candidate "$cand" --incumbent "$inc" \
    --out "$out/$name" --workers "$workers" --quiet "$@"
}
each='runs/v10/a3d-{task}/model.pt'  # each task's A3D run; `{task}` binds per task in one argument
for task in "$@"; do
  case $task in screw|push|pull|pickup) ;; *) echo "unknown task $task; valid: screw push pull pickup" >&2; exit 2 ;; esac
  ckpt=${each//\{task\}/$task}
  [ -f "$ckpt" ] || { echo "no finished A3D run at $ckpt (bash scripts/train_v10_models.sh 2 a3d $task)" >&2; exit 2; }
  select_one "adaptation-$task" "$task" a3d-no-adapt a3d --candidate-arg "checkpoint=$ckpt" \
    --incumbent-arg "checkpoint=$ckpt"
  case $task in push|pull) drawers=1 ;; esac
done
if [ "${drawers:-0}" = 1 ]; then
  if [ -f "${each//\{task\}/push}" ] && [ -f "${each//\{task\}/pull}" ]; then
    select_one shown-height push,pull a3d a3d --candidate-arg "checkpoint=$each" --candidate-arg scale_to=0 \
      --incumbent-arg "checkpoint=$each"
  else
    echo "shown-height waits for both push and pull A3D runs (runs/v10/a3d-push, runs/v10/a3d-pull)" >&2
  fi
fi
