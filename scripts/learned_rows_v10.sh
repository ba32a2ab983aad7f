#!/usr/bin/env bash
# Benchmark 1.0's learned rows after their selection (issue 56 items 4-5), each part resumable cell by
# cell into leaderboard/v1.0/cells (a finished cell is skipped, an unfinished one resumes):
#   columns  DP3, A3D, A3D w/o Top-K and A3D w/o Adaptation on the train and validation tiers at the
#            protocol (3 rounds x 100 episodes, base seed 0), with the shipped checkpoints
#            (assets/checkpoints/METHOD-TASK.pt, scripts/ship_v10_models.sh). Run before the final
#            run: DP3 and w/o Top-K meet their first episodes here, not on the test tier.
#   final    the one final run of the four learned rows on the locked test tier (3 x 100, base
#            seed 0; `a3d-bench benchmark --final`, which writes its ledger line first). Needs
#            REQUESTED_BY and REASON, and refuses shipped checkpoints or code that git does not hold
#            as committed: the ledger records the code commit and each checkpoint's sha256.
#   oracles  the reference rows' final run (oracle, oracle-blind) at 1 round x 100, the size their
#            train and validation cells have (scripts/calibrate_v10.sh); the same two variables.
# A final run stopped part way (a killed job, a session's end) goes on under its own id when this is
# run again on the same commit (a `continues` ledger line; docs/protocol.md): commit nothing between.
# Usage: bash scripts/learned_rows_v10.sh PART [PART ...]   (columns final oracles; WORKERS=2 cells
#        at once; TASKS=screw,push,pull,pickup; OUT=leaderboard/v1.0/cells)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: $0 PART [PART ...]  (columns final oracles)" >&2; exit 2; }
out=${OUT:-leaderboard/v1.0/cells}
workers=${WORKERS:-2}
tasks=${TASKS:-screw,push,pull,pickup}
learned=dp3,a3d,a3d-no-topk,a3d-no-adapt
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
for part in "$@"; do
  case $part in columns|final|oracles) ;; *) echo "unknown part $part; valid: columns final oracles" >&2; exit 2 ;; esac
done
bench=(.venv/bin/a3d-bench benchmark --out "$out" --tasks "$tasks" --seed 0 --workers "$workers" --quiet)

shipped_and_committed() {  # CHECKPOINTS(0|1): each learned row's checkpoint shipped and committed; the code committed
  local task missing=0
  [ "$1" = 1 ] && for task in ${tasks//,/ }; do
    for m in a3d dp3; do
      local f=assets/checkpoints/$m-$task.pt
      [ -f "$f" ] || { echo "$f is not shipped (bash scripts/ship_v10_models.sh $m $task)" >&2; missing=1; continue; }
      git ls-files --error-unmatch "$f" > /dev/null 2>&1 || { echo "$f is not committed" >&2; missing=1; }
    done
  done
  [ "$missing" = 0 ] || exit 2
  if [ -n "$(git status --porcelain --untracked-files=no)" ]; then
    echo "uncommitted changes to tracked files: a final run records the code commit, commit them first" >&2
    git status --short --untracked-files=no >&2
    exit 2
  fi
}

final() {  # METHODS EPISODES ROUNDS CHECKPOINTS(0|1)
  [ -n "${REQUESTED_BY:-}" ] && [ -n "${REASON:-}" ] || {
    echo "a final run needs REQUESTED_BY (who asks) and REASON (why now): the ledger keeps both" >&2; exit 2; }
  shipped_and_committed "$4"
  "${bench[@]}" --final --methods "$1" --episodes "$2" --rounds "$3" \
    --requested-by "$REQUESTED_BY" --reason "$REASON"
}

for part in "$@"; do
  echo "== $(date -u +%FT%TZ) $part" >&2
  case $part in
    columns) "${bench[@]}" --methods "$learned" --splits train,validation --episodes 100 --rounds 3 ;;
    final) final "$learned" 100 3 1 ;;
    oracles) final oracle,oracle-blind 100 1 0 ;;
  esac
done
