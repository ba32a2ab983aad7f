"""a3d-bench."""
