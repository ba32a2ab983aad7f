"""The A3D task suite: four ManiSkill3 envs sharing one dual-arm support scene and protocol."""
from __future__ import annotations

from .config import ConfigError, TaskConfig  # noqa: F401
from .pickup import PickUpEnv
from .pull import PullEnv
from .push import PushEnv
from .screw import ScrewEnv

ENV_CLASSES = {"screw": ScrewEnv, "push": PushEnv, "pull": PullEnv, "pickup": PickUpEnv}
TASKS = {name: cls.env_id for name, cls in ENV_CLASSES.items()}


def _drop_time_limit_wrappers() -> None:
    """ManiSkill's registration wraps every env in its TimeLimit wrapper, which replaces `truncated`
    by a torch tensor; an A3D episode ends by its attempts (`terminated`), so gym.make returns the
    env without it and step() gives `terminated` and `truncated` as two Python bools."""
    import gymnasium

    for env_id in TASKS.values():
        gymnasium.registry[env_id].additional_wrappers = ()


_drop_time_limit_wrappers()
