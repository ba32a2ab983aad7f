"""The A3D task suite: four ManiSkill3 envs sharing one dual-arm support scene and protocol."""
from __future__ import annotations

from .config import ConfigError, TaskConfig  # noqa: F401
from . import pull, push, screw  # noqa: F401  (register the envs)

TASKS = {"screw": "A3D-Screw-v1", "push": "A3D-Push-v1", "pull": "A3D-Pull-v1"}
