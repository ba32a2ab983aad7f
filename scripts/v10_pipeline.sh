#!/usr/bin/env bash
# Benchmark 1.0's learned rows (issue 56), the part that needs no decision by a person: the four
# training sets, DP3 and A3D on each task, then the selections on validation. Every stage is the
# resumable script that owns it, so running this again after an interruption (a killed job, a new
# session) goes on where the work stopped and skips what is finished:
#   1. scripts/generate_v10_datasets.sh 2 TASK      datasets/a3d-TASK-train/5.0.0/
#   2. scripts/train_v10_models.sh THREADS dp3 TASK runs/v10/dp3-TASK/model.pt
#   3. scripts/train_v10_models.sh THREADS a3d TASK runs/v10/a3d-TASK/model.pt
#   4. scripts/select_v10.sh TASK...                leaderboard/v1.0/selections/
# What follows needs a person: reading the selections, shipping (scripts/ship_v10_models.sh) and
# the one final run on the test tier (docs/protocol.md), so this script stops before them.
# `STATUS=1 bash scripts/v10_pipeline.sh` prints what is finished and starts nothing.
# Usage: bash scripts/v10_pipeline.sh [TASK ...]   (default: screw push pull pickup; THREADS=2;
#        JOBS=1; STAGES="data dp3 a3d select" to do a part; log: runs/logs/v10-pipeline.log)
# JOBS=N trains N tasks at once, each on THREADS threads (the tasks dealt round-robin into N lanes):
# on 2 cores JOBS=2 THREADS=1 trains 1.24x (A3D) / 1.13x (DP3) the steps per second of JOBS=1
# THREADS=2 (benchmarks/train_threads.py; docs/results.md, "Benchmark 1.0's learned models").
set -euo pipefail
cd "$(dirname "$0")/.."
TASKS=${*:-screw push pull pickup}
THREADS=${THREADS:-2}
JOBS=${JOBS:-1}
STAGES=${STAGES:-"data dp3 a3d select"}
for task in $TASKS; do
  case $task in screw|push|pull|pickup) ;; *) echo "unknown task $task; valid: screw push pull pickup" >&2; exit 2 ;; esac
done
case $JOBS in ''|*[!0-9]*|0) echo "JOBS must be a whole number >= 1, got '$JOBS'" >&2; exit 2 ;; esac
for stage in $STAGES; do
  case $stage in data|dp3|a3d|select) ;; *) echo "unknown stage $stage; valid: data dp3 a3d select" >&2; exit 2 ;; esac
done

status() {
  for task in $TASKS; do
    local d=datasets/a3d-$task-train/5.0.0 data=missing
    if [ -f "$d/data.h5" ]; then data=made
    elif [ -f "$d/manifest.json" ]; then data="published card, data.h5 to rebuild"
    elif [ -d "$d" ]; then data=partial; fi
    local line="$task: data $data"
    for m in dp3 a3d; do
      local r=runs/v10/$m-$task state=not-started
      [ -f "$r/last.pt" ] && state=partial
      [ -f "$r/model.pt" ] && state=done
      line+="; $m $state"
    done
    local sel=leaderboard/v1.0/selections/adaptation-$task
    if [ -f "$sel/selection.json" ]; then line+="; adaptation decided"
    elif [ -d "$sel" ]; then line+="; adaptation partial"; fi
    echo "$line"
  done
  if [ -f leaderboard/v1.0/selections/shown-height/selection.json ]; then echo "shown-height decided"; fi
}

train_in_lanes() {  # METHOD: every task trained, JOBS lanes at once; fails if any lane failed
  local method=$1 lane pids=() i=0 failed=0
  local -a lanes=()
  for task in $TASKS; do lanes[$(( i % JOBS ))]+="$task "; i=$(( i + 1 )); done
  for lane in "${lanes[@]}"; do
    bash scripts/train_v10_models.sh "$THREADS" "$method" $lane &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
  [ "$failed" = 0 ] || { echo "== $(date -u +%FT%TZ) stage $method: a lane failed (runs/logs/train-v10-$method.log)" >> "$log"; exit 1; }
}

if [ "${STATUS:-0}" = 1 ]; then status; exit 0; fi
mkdir -p runs/logs
log=runs/logs/v10-pipeline.log
for stage in $STAGES; do
  echo "== $(date -u +%FT%TZ) stage $stage: $TASKS" >> "$log"
  case $stage in
    data) bash scripts/generate_v10_datasets.sh 2 $TASKS ;;
    dp3|a3d) train_in_lanes "$stage" ;;
    select) WORKERS=$(( JOBS * THREADS )) bash scripts/select_v10.sh $TASKS >> "$log" 2>&1 ;;
  esac
done
echo "== $(date -u +%FT%TZ) pipeline done; next: read leaderboard/v1.0/selections, then scripts/ship_v10_models.sh" >> "$log"
status >> "$log"
