"""`A3D-Pull-v2`: the tool pulls a drawer box (or sliding door) out along its rails by its travel."""
from __future__ import annotations

from .config import TaskConfig
from .registration import register_task
from .rail import RailEnv


@register_task("pull")  # registers TASKS["pull"], without the TimeLimit wrapper
class PullEnv(RailEnv):
    default_config = TaskConfig(support_preload=8.0, yaw_range=30.0, pos_noise=0.05)
    sign = 1.0
    start_open = False
