"""The A3D task suite: four ManiSkill3 envs sharing one dual-arm support scene and protocol.

`TASKS` (task name -> env id) and the config types are light; the env classes (`ENV_CLASSES`,
`ScrewEnv`, ...) import ManiSkill and are loaded on first access, which also registers them
with gymnasium.
"""
from __future__ import annotations

import importlib

from .config import TaskConfig  # noqa: F401  (re-exported)
from .registration import TASKS  # noqa: F401

# task -> the class its module a3d_bench/tasks/<task>.py defines
_ENV_CLASS_NAMES = {"screw": "ScrewEnv", "push": "PushEnv", "pull": "PullEnv", "pickup": "PickUpEnv"}


def _env_class(task: str):
    return getattr(importlib.import_module(f".{task}", __name__), _ENV_CLASS_NAMES[task])


def __getattr__(name: str):
    if name == "ENV_CLASSES":
        return {task: _env_class(task) for task in TASKS}
    for task, cls_name in _ENV_CLASS_NAMES.items():
        if name == cls_name:
            return _env_class(task)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
