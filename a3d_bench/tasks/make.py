"""`make_env`: a task's env by name, the one way every runner (evaluation, generation, Ray actors,
adaptation, probes) builds one. Lives beside the task registry so that the layers that run
episodes depend on the tasks, never on each other. Importing this module is light; calling it loads
ManiSkill and registers the envs."""
from __future__ import annotations

from ..errors import ConfigError
from .registration import TASKS


def make_env(task: str, split: str, overrides: dict | None = None, catalog=None, **kwargs):
    """gym.make of a task with its default config updated by `overrides` (validated)."""
    if task not in TASKS:
        raise ConfigError(f"unknown task {task!r}; valid: {', '.join(TASKS)}")
    import gymnasium as gym

    from . import ENV_CLASSES  # registers the envs with gymnasium

    cfg = ENV_CLASSES[task].default_config.with_(**(overrides or {}))
    return gym.make(TASKS[task], split=split, config=cfg, catalog=catalog, render_backend="cpu", **kwargs)
