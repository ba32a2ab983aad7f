"""a3d-bench: benchmark and dataset toolkit for dual-arm assembly with adaptive support (A3D)."""

__version__ = "0.3.0.dev0"
# the task semantics (physics, observation, hidden parameters, scoring): results, datasets and
# checkpoints of different benchmark versions are not comparable. 0.1: a3d-bench 0.1.x; 0.2:
# 0.2.x (nothing hidden); 0.3: hidden kinematics and dynamics, env ids A3D-*-v2; 0.4: pick-up's
# hidden load decides where the support must grasp (A3D-PickUp-v3; the other tasks as in 0.3).
BENCHMARK_VERSION = "0.4"
# each task's own version: the newest benchmark version that changed it. A result, dataset or
# checkpoint of a task is comparable with another of the same task version (docs/design.md).
TASK_VERSIONS = {"screw": "0.3", "push": "0.3", "pull": "0.3", "pickup": "0.4"}


def benchmark_version(task: str | None = None) -> str:
    """The benchmark version a task's records carry (`task` None: the benchmark's own version)."""
    if task is None:
        return BENCHMARK_VERSION
    if task not in TASK_VERSIONS:
        raise KeyError(f"unknown task {task!r}; valid: {', '.join(TASK_VERSIONS)}")
    return TASK_VERSIONS[task]


def benchmark_of(code_version: str | None) -> str | None:
    """The benchmark version an a3d-bench release implemented (None when unknown)."""
    if not code_version:
        return None
    parts = str(code_version).split(".")
    return ".".join(parts[:2]) if parts[0] == "0" and len(parts) > 1 else None
