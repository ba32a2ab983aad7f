"""a3d-bench: benchmark and dataset toolkit for dual-arm assembly with adaptive support (A3D)."""

__version__ = "0.3.0.dev0"
# the task semantics (physics, observation, hidden parameters, scoring): results, datasets and
# checkpoints of different benchmark versions are not comparable. 0.1: a3d-bench 0.1.x; 0.2:
# 0.2.x (nothing hidden); 0.3: hidden kinematics and dynamics, env ids A3D-*-v2.
BENCHMARK_VERSION = "0.3"


def benchmark_of(code_version: str | None) -> str | None:
    """The benchmark version an a3d-bench release implemented (None when unknown)."""
    if not code_version:
        return None
    parts = str(code_version).split(".")
    return ".".join(parts[:2]) if parts[0] == "0" and len(parts) > 1 else None
