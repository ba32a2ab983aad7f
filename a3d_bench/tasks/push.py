"""`A3D-Push-v2`: the tool pushes a drawer box (or sliding door) along its rails until closed."""
from __future__ import annotations

from mani_skill.utils.registration import register_env

from .config import TaskConfig
from .rail import RailEnv


@register_env("A3D-Push-v2")  # no TimeLimit wrapper: an episode ends by its attempts (terminated)
class PushEnv(RailEnv):
    task_category = "push"
    env_id = "A3D-Push-v2"
    default_config = TaskConfig(support_preload=8.0, yaw_range=30.0, pos_noise=0.05)
    sign = -1.0
    start_open = True
