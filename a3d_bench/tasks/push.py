"""`A3D-Push-v2`: the tool pushes a drawer box (or sliding door) along its rails until closed."""
from __future__ import annotations

from .config import TaskConfig
from .registration import register_task
from .rail import RailEnv


@register_task("push")  # registers TASKS["push"], without the TimeLimit wrapper
class PushEnv(RailEnv):
    default_config = TaskConfig(support_preload=8.0, yaw_range=30.0, pos_noise=0.05)
    sign = -1.0
    start_open = True
