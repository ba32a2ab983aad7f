"""The A3D task suite: four ManiSkill3 envs sharing one dual-arm support scene and protocol."""
from __future__ import annotations

from .config import ConfigError, TaskConfig  # noqa: F401
from .pickup import PickUpEnv
from .pull import PullEnv
from .push import PushEnv
from .screw import ScrewEnv

ENV_CLASSES = {"screw": ScrewEnv, "push": PushEnv, "pull": PullEnv, "pickup": PickUpEnv}
TASKS = {name: cls.env_id for name, cls in ENV_CLASSES.items()}
