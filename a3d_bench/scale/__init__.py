"""Where the work runs: the optional Ray backend (scale/ray_backend.py) beside the local worker processes."""
