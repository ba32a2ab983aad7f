"""The A3D task suite: four ManiSkill3 envs sharing one dual-arm support scene and protocol.

`TASKS` (task name -> env id) and the config types are light; the env classes (`ENV_CLASSES`,
`ScrewEnv`, ...) import ManiSkill and are loaded on first access, which also registers them
with gymnasium.
"""
from __future__ import annotations

import importlib

from .config import ConfigError, TaskConfig  # noqa: F401  (re-exported)
from .registration import TASKS  # noqa: F401

_ENV_MODULES = {"screw": ("screw", "ScrewEnv"), "push": ("push", "PushEnv"),
                "pull": ("pull", "PullEnv"), "pickup": ("pickup", "PickUpEnv")}
_CLASS_TO_TASK = {cls_name: task for task, (_, cls_name) in _ENV_MODULES.items()}


def _env_class(task: str):
    module, cls_name = _ENV_MODULES[task]
    return getattr(importlib.import_module(f".{module}", __name__), cls_name)


def __getattr__(name: str):
    if name == "ENV_CLASSES":
        return {task: _env_class(task) for task in TASKS}
    if name in _CLASS_TO_TASK:
        return _env_class(_CLASS_TO_TASK[name])
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
