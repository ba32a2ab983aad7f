"""Training A3D and DP3: dataset -> cached model inputs (prepared), the three objectives (losses),
the resumable trainers (train, dp3_train), augmentation (augment) and curves (curves). Checkpoints
are read and written by a3d_bench/models/checkpoint.py; online adaptation is a workflow
(a3d_bench/workflows/adapt.py)."""
