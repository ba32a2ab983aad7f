"""Typed, frozen task configuration, validated at construction (documented defaults per task)."""
from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

from ..errors import ConfigError, reject_unknown_keys

TOOL_ARM_MODES = ("posed",)  # benchmark 0.1's "parked" arm re-runs at the git tag benchmark-0.4


@dataclass(frozen=True)
class TaskConfig:
    """Everything that sets a task's physics and scoring. Units: m, s, N, deg.

    The difficulty knob is `strength_scale`: it multiplies each assembly's coupling strength
    (thread torque / rail friction in the catalog, itself 3x the base's table friction).
    """

    max_attempts: int = 3
    sim_freq: int = 200
    control_freq: int = 20
    # the support gripper (floating Panda hand) and its support model
    support_stiffness: float = 1e4      # N/m root PD stiffness
    support_damping: float = 200.0
    support_force_limit: float = 300.0  # N per root joint
    support_preload: float = 2.0        # N of contact force at which the approach stops and holds
    support_clearance: float = 0.08     # m: TCP start distance from p_sp along d
    support_speed: float = 0.15         # m/s approach speed
    support_max_overshoot: float = 0.03  # m past p_sp before the approach gives up (no contact)
    point_tolerance: float = 0.015      # m: p_sp must be this close to the base part's cloud
    # the tool arm: "posed" = mounted facing the operation, its hand kept on the grasp by IK (the only
    # mode since benchmark 1.0; kept as a setting so that every stored task config names it)
    tool_arm: str = "posed"
    tool_arm_collisions: bool = False   # posed arm collides with the support gripper (harder variant)
    # fraction of the robots' visual-mesh triangles kept (quadric decimation, sim/visual_lod.py);
    # 1.0 = the stock meshes. Only what the cameras see of the arms changes (they occlude parts).
    robot_mesh_detail: float = 0.1
    # the operation
    strength_scale: float = 1.0
    op_speed: float = 0.0               # deg/s (screw) or m/s (rail, lift); 0 = the task's default
    settle_time: float = 0.3            # s of simulation after the support closes, before the operation
    # thresholds on the base's motion during one attempt
    max_translation: float = 0.02       # m
    max_rotation: float = 5.0           # deg
    goal_tolerance: float = 0.05        # fraction of the operation that may be missing at success
    # observation
    camera_width: int = 128
    camera_height: int = 128
    points_per_part: int = 2048
    # randomisation of the furniture pose per episode
    pos_noise: float = 0.02             # m, uniform in x and y
    yaw_range: float = 180.0            # deg, uniform in [-yaw_range, yaw_range]
    reward_alpha: float = 1.0
    reward_beta: float = 1.0
    # hidden episode parameters (tasks/hidden.py): "all" drawn from the task's prior (the benchmark),
    # "none" all nominal, or comma-separated names drawn (the rest nominal)
    hidden: str = "all"
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        self._check_types()
        positive = ("max_attempts", "sim_freq", "control_freq", "support_stiffness", "support_force_limit",
                    "support_clearance", "support_speed", "strength_scale", "max_translation", "max_rotation",
                    "camera_width", "camera_height", "points_per_part")
        for name in positive:
            if not getattr(self, name) > 0:
                raise ConfigError(f"TaskConfig.{name} must be > 0, got {getattr(self, name)!r}")
        if self.sim_freq % self.control_freq:
            raise ConfigError(f"sim_freq ({self.sim_freq}) must be a multiple of control_freq ({self.control_freq})")
        if not 64 <= self.camera_width <= 1280 or not 64 <= self.camera_height <= 720:
            raise ConfigError(f"camera resolution {self.camera_width}x{self.camera_height} outside 64x64..1280x720")
        non_negative = ("support_damping", "support_preload", "support_max_overshoot", "point_tolerance", "op_speed",
                        "settle_time", "pos_noise", "reward_alpha", "reward_beta")
        for name in non_negative:
            if getattr(self, name) < 0:
                raise ConfigError(f"TaskConfig.{name} must be >= 0, got {getattr(self, name)!r}")
        if not 0 <= self.goal_tolerance < 1:
            raise ConfigError(f"TaskConfig.goal_tolerance must be in [0, 1), got {self.goal_tolerance!r}")
        if self.tool_arm not in TOOL_ARM_MODES:
            raise ConfigError(f"TaskConfig.tool_arm must be one of {', '.join(TOOL_ARM_MODES)}, got {self.tool_arm!r}"
                              + (" (benchmark 0.1's parked arm re-runs at the git tag benchmark-0.4)"
                                 if self.tool_arm == "parked" else ""))
        if not 0.0 < self.robot_mesh_detail <= 1.0:
            raise ConfigError(f"TaskConfig.robot_mesh_detail must be in (0, 1], got {self.robot_mesh_detail!r}")
        if not 0 <= self.yaw_range <= 180:
            raise ConfigError(f"yaw_range must be in [0, 180] deg, got {self.yaw_range}")

    def _check_types(self) -> None:
        """Every field against its declared type: integers must be whole numbers, numbers finite
        (a NaN preload used to run a whole evaluation and report 0 %), flags true/false."""
        for f in fields(self):
            v = getattr(self, f.name)
            kind = str(f.type)
            if kind == "bool":
                ok, want = isinstance(v, (bool, np.bool_)), "true or false"
            elif kind == "int":
                ok = isinstance(v, numbers.Integral) and not isinstance(v, (bool, np.bool_))
                want = "a whole number"
            elif kind == "float":
                ok = isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_)) and math.isfinite(v)
                want = "a finite number"
            elif kind == "str":
                ok, want = isinstance(v, str), "a string"
            else:
                continue
            if not ok:
                raise ConfigError(f"TaskConfig.{f.name} must be {want}, got {v!r}")

    def with_(self, **changes) -> "TaskConfig":
        reject_unknown_keys(changes, asdict(self), "TaskConfig field(s)")
        return replace(self, **changes)

    def to_dict(self) -> dict:
        return asdict(self)
