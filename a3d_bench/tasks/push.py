"""`A3D-Push-v4`: the tool pushes a drawer box (or sliding door) along its rails until closed."""
from __future__ import annotations

from .defaults import TASK_DEFAULTS
from .registration import register_task
from .rail import RailEnv


@register_task("push")  # registers TASKS["push"], without the TimeLimit wrapper
class PushEnv(RailEnv):
    default_config = TASK_DEFAULTS["push"].config
    sign = -1.0
    start_open = True
