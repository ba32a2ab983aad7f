"""Training A3D: dataset -> cached model inputs (prepared), the three objectives (losses), the
resumable trainer (train), checkpoints with compatibility checks (checkpoint), curves (curves)
and online adaptation (adapt)."""
