"""The A3D task suite: four ManiSkill3 envs sharing one dual-arm support scene and protocol."""
from __future__ import annotations

from .config import ConfigError, TaskConfig  # noqa: F401
from . import screw  # noqa: F401  (registers A3D-Screw-v1)

TASKS = {"screw": "A3D-Screw-v1"}
