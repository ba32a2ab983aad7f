"""`A3D-Pull-v4`: the tool pulls a drawer box (or sliding door) out along its rails by its travel."""
from __future__ import annotations

from .defaults import TASK_DEFAULTS
from .registration import register_task
from .rail import RailEnv


@register_task("pull")  # registers TASKS["pull"], without the TimeLimit wrapper
class PullEnv(RailEnv):
    default_config = TASK_DEFAULTS["pull"].config
    sign = 1.0
    start_open = False
