"""`A3D-Pull-v2`: the tool pulls a drawer box (or sliding door) out along its rails by its travel."""
from __future__ import annotations

from mani_skill.utils.registration import register_env

from .config import TaskConfig
from .rail import RailEnv


@register_env("A3D-Pull-v2")  # no TimeLimit wrapper: an episode ends by its attempts (terminated)
class PullEnv(RailEnv):
    task_category = "pull"
    env_id = "A3D-Pull-v2"
    default_config = TaskConfig(support_preload=8.0, yaw_range=30.0, pos_noise=0.05)
    sign = 1.0
    start_open = False
