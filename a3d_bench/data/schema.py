"""The dataset schema: one row per support attempt, columnar. Versioned major.minor:
a reader accepts any minor of its own major (minors only add fields) and refuses other majors.

Field shapes below are per sample; N = points per part, P = 2 parts (base, operated; the
operated slot is zeros with n_parts = 1 for pick-up).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SCHEMA_VERSION = "1.2"  # 1.1 (benchmark v0.3): tool_grasp and the hidden_<name> labels; 1.2: motion
STR = "str"


class DatasetError(ValueError):
    """A dataset that cannot be read as this code's schema, or bad dataset arguments."""


@dataclass(frozen=True)
class Field:
    name: str
    shape: tuple  # per-sample shape; "N" stands for points per part
    dtype: str
    doc: str
    since: str = "1.0"  # the schema minor that added the field (older files lack it)

    def required_in(self, version: str) -> bool:
        return int(str(version).split(".")[1]) >= int(self.since.split(".")[1])


FIELDS: tuple[Field, ...] = (
    Field("points", (2, "N", 6), "float32", "per-part world-frame xyz + unit normal before the attempt (base, operated)"),
    Field("n_parts", (), "int8", "1 (pick-up: base only) or 2"),
    Field("p_op", (3,), "float32", "operation point (world, m)"),
    Field("op_direction", (3,), "float32", "label (privileged, not in the observation since v0.3): unit direction of "
                                           "the tool's motion"),
    Field("tool_state", (7,), "float32", "pose of what the tool holds [xyz, qw qx qy qz]"),
    Field("tool_grasp", (7,), "float32", "the tool hand's grasp pose (TCP [xyz, qw qx qy qz], z = approach)", "1.1"),
    Field("has_support", (), "bool", "false when the sampler chose no support"),
    Field("support_point", (3,), "float32", "p_sp (world, m); zeros without support"),
    Field("support_rotation", (9,), "float32", "R row-major; R[:, 2] = -d"),
    Field("support_direction", (3,), "float32", "d, from the surface toward the gripper"),
    Field("m", (12,), "float32", "the base's relative SE(3) over the attempt, 3x4 row-major (start frame)"),
    Field("motion", (6,), "float32", "the base's motion over the attempt in the world frame: origin translation "
                                     "(m) and rotation vector (rad)", "1.2"),
    Field("translation", (), "float32", "base translation over the attempt (m)"),
    Field("rotation", (), "float32", "base rotation angle over the attempt (deg)"),
    Field("max_translation", (), "float32", "largest translation during the operation (m)"),
    Field("max_rotation", (), "float32", "largest rotation during the operation (deg, yaw unwrapped)"),
    Field("goal_completion", (), "float32", "fraction of the operation achieved in [0, 1]"),
    Field("g_d", (), "float32", "displacement term: max(translation / threshold, rotation / threshold)"),
    Field("g_c", (), "float32", "completion term: 1 - goal_completion"),
    Field("reward", (), "float32", "r = clamp(1 - (alpha g_d + beta g_c), 0, 1)"),
    Field("success", (), "bool", "goal reached with the base within thresholds"),
    Field("valid", (), "bool", "false for invalid actions (reason says why)"),
    Field("reason", (), STR, "ok | displaced | goal_missed | collision | off_part | ..."),
    Field("episode_id", (), "int64", "episode index within the dataset"),
    Field("attempt", (), "int8", "attempt index; the context of a sample is attempts 0..attempt-1 of its episode"),
    Field("episode_seed", (), "int64", "the env seed that reproduces the episode"),
    Field("sampler", (), STR, "which sampler chose this action (random / heuristic / method name)"),
    Field("assembly", (), STR, "catalog assembly id"),
    Field("furniture_type", (), STR, "catalog furniture type"),
    Field("base_part", (), STR, "catalog part id of the base"),
    Field("operated_part", (), STR, "catalog part id of the operated part ('' for pick-up)"),
)
FIELD_BY_NAME = {f.name: f for f in FIELDS}
HIDDEN_PREFIX = "hidden_"  # + a hidden parameter's name: one float32 label per row, the task's prior


def hidden_field(name: str) -> Field:
    return Field(name, (), "float32", "label: the episode's hidden parameter (never in the observation)", "1.1")


def row_fields(keys) -> tuple[Field, ...]:
    """The schema fields plus the hidden labels that rows (or a file) with these keys carry."""
    return FIELDS + tuple(hidden_field(k) for k in sorted(keys) if k.startswith(HIDDEN_PREFIX))


def sample_shape(f: Field, n_points: int) -> tuple:
    return tuple(n_points if s == "N" else s for s in f.shape)


def check_compatible(version: str, where: str) -> None:
    try:
        major = int(str(version).split(".")[0])
    except ValueError:
        raise DatasetError(f"{where}: unreadable schema version {version!r}") from None
    if major != int(SCHEMA_VERSION.split(".")[0]):
        raise DatasetError(f"{where}: schema {version} is incompatible with this reader (schema {SCHEMA_VERSION}); "
                           f"use an a3d-bench release with schema major {major} or regenerate the dataset")


def empty_columns(n_points: int, fields: tuple[Field, ...] = FIELDS) -> dict[str, list]:
    return {f.name: [] for f in fields}


def to_array(f: Field, values: list, n_points: int) -> np.ndarray:
    if f.dtype == STR:
        return np.asarray([str(v) for v in values], dtype=object)
    return np.asarray(values, dtype=f.dtype).reshape((len(values),) + sample_shape(f, n_points))
