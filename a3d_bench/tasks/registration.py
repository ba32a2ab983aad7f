"""The task names and their ManiSkill env ids, and the decorator that registers an env under one.

This module imports neither ManiSkill nor any env, so code that only needs the task names (the
CLI's validation, the model configs, the data and report layers) does not pay ManiSkill's
import (~7 s); an env module registers itself when it is imported (tasks/__init__.py loads them
on first use of ENV_CLASSES).
"""
from __future__ import annotations

# benchmark 1.0 (one suffix for the four); the ids of earlier versions, refused by name (tag benchmark-0.4)
RETIRED_IDS: dict[str, str] = {
    "A3D-Screw-v1": "0.1-0.2.1", "A3D-Push-v1": "0.1-0.2.1", "A3D-Pull-v1": "0.1-0.2.1", "A3D-PickUp-v1": "0.1-0.2.1",
    "A3D-Screw-v2": "0.3", "A3D-Push-v2": "0.3", "A3D-Pull-v2": "0.3", "A3D-PickUp-v2": "0.3", "A3D-PickUp-v3": "0.4",
}

TASKS: dict[str, str] = {
    "screw": "A3D-Screw-v4",
    "push": "A3D-Push-v4",
    "pull": "A3D-Pull-v4",
    "pickup": "A3D-PickUp-v4",
}


def register_task(task: str):
    """Class decorator: registers the env under TASKS[task] with ManiSkill and gymnasium, sets its
    `env_id` and `task_category`, and removes ManiSkill's TimeLimit wrapper.

    ManiSkill's registration wraps every env in its TimeLimit wrapper; an A3D episode ends by its
    attempts (`terminated`), so gym.make returns the env without it. step() gives `terminated` and
    `truncated` as (1,) torch tensors, ManiSkill's form (docs/design.md, "ManiSkill's conventions").
    """
    if task not in TASKS:
        raise ValueError(f"unknown task {task!r}; add it to TASKS ({', '.join(TASKS)}) first")
    env_id = TASKS[task]

    def _register(cls):
        import gymnasium
        from mani_skill.utils.registration import register_env

        cls.env_id = env_id
        cls.task_category = task
        register_env(env_id)(cls)
        gymnasium.registry[env_id].additional_wrappers = ()
        return cls

    return _register
