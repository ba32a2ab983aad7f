# Sourced by train_frame_models.sh: where the operation-frame issue's (#37)
# runs lie. frame_run METHOD TASK prints the training run's folder: runs/frame/METHOD-TASK
# for dataset version 4.0.0, runs/frame/METHOD-TASK-VERSION for another VERSION (the environment's).
VERSION=${VERSION:-4.0.0}
frame_run() {
  local run=runs/frame/$1-$2
  [ "$VERSION" = 4.0.0 ] || run=$run-$VERSION
  echo "$run"
}
