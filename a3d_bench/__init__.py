"""a3d-bench: benchmark and dataset toolkit for dual-arm assembly with adaptive support (A3D)."""

__version__ = "0.2.1"
