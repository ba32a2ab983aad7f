"""a3d-bench: benchmark and dataset toolkit for dual-arm assembly with adaptive support (A3D)."""

__version__ = "1.0.0.dev0"
# the task semantics (physics, observation, hidden parameters, scoring): results, datasets and
# checkpoints of different benchmark versions are not comparable. 0.1: a3d-bench 0.1.x; 0.2:
# 0.2.x (nothing hidden); 0.3: hidden kinematics and dynamics, env ids A3D-*-v2; 0.4: pick-up's
# hidden load decides where the support must grasp (A3D-PickUp-v3; the other tasks as in 0.3);
# 1.0: one version for the four tasks (A3D-*-v4): catalog 2.0.0's train / validation / test tiers,
# the Franka Hand on pick-up's support, a liftable pick-up load, one start-pose rule for every method.
BENCHMARK_VERSION = "1.0"
# each task's own version: the newest benchmark version that changed it. A result, dataset or
# checkpoint of a task is comparable with another of the same task version (docs/design.md).
TASK_VERSIONS = {"screw": "1.0", "push": "1.0", "pull": "1.0", "pickup": "1.0"}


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


def evaluate(method, task: str, split: str = "train", *, episodes: int = 100, rounds: int = 3, seed: int = 0,
             method_args: dict | None = None, task_overrides: dict | None = None, out=None, resume: bool = False,
             overwrite: bool = False, catalog=None, progress: bool = False):
    """Evaluate a method on a task and split at the protocol; returns (summary, episodes, attempts):
    summary.json's figures as a dict and the episode and attempt tables as pandas DataFrames.

        import a3d_bench
        summary, episodes, attempts = a3d_bench.evaluate("heuristic", task="screw", episodes=2, rounds=1)
        summary, episodes, attempts = a3d_bench.evaluate(MySupport, task="push")  # a SupportMethod subclass

    `method`: a registered name, an entry point, "package.module:Class" or a SupportMethod subclass;
    every argument: a3d_bench.eval.api.evaluate. The same run as `a3d-bench evaluate`."""
    # the package root's one reach up the layers, inside the function: `import a3d_bench` stays light
    # (docs/design.md, "Layers"; tests/unit/test_layers.py allows it only here)
    from .eval.api import evaluate as run

    return run(method, task, split, episodes=episodes, rounds=rounds, seed=seed, method_args=method_args,
               task_overrides=task_overrides, out=out, resume=resume, overwrite=overwrite, catalog=catalog,
               progress=progress)
