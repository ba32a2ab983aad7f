"""What each task is before any scene exists, as light data (no ManiSkill, no SAPIEN): its default
TaskConfig, its hidden prior and the support protocol's flags. The env classes take their class
attributes from here (tasks/screw.py, rail.py, pickup.py), and everything that only needs these
facts (the report's config keys, the protocol's orientation rule, a dataset's identity, the stale
check) reads them here without loading the simulator.
"""
from __future__ import annotations

from dataclasses import dataclass

from .config import TaskConfig
from .hidden import BASE_HIDDEN, HiddenParam

PICKUP_FINGERS_OPEN = 0.04  # m: the support approaches a rim with open fingers and closes them on it
LOAD_MASS = (1.5, 3.5)      # kg: pick-up's hidden load (benchmark 1.0; 0.4: 2-4 kg with the spring hand)
LOAD_OFFSET = (0.3, 0.9)    # where it sits, as a fraction of the object's half-extent
# screw's thread friction torque / the catalog's (as benchmark 0.3; the calibration of 1.0 measured
# 0.35-0.8 as the lower end with both hands: docs/results.md, "Screw's floor and the static rule")
TORQUE_SCALE = (0.5, 1.8)
# the thread torque is at least this x the episode's table-friction torque (friction_scale x
# mass_scale x the catalog's, which is a third of the catalog's thread torque): an unsupported base
# always spins (0.3 drew low torque with high friction and mass, and `none` held 1 episode in 300)
UNSUPPORTED_SPIN = 1.5


@dataclass(frozen=True)
class TaskDefaults:
    config: TaskConfig                 # the task's default physics and scoring
    hidden_prior: tuple[HiddenParam, ...]
    fingers_radial: bool = False       # the protocol opens the fingers across a wall (pick-up's rim grasp)
    finger_start: float = 0.0          # finger opening (m) at the support's start pose


RAIL_PRIOR = (
    HiddenParam("rail_friction_scale", 1.0, 0.7, 1.5, doc="rail friction / the catalog's"),
    HiddenParam("rail_asymmetry", 0.0, -0.8, 0.8,
                doc="signed yaw torque on the base / (rail friction x half-width); sign = side"),
) + BASE_HIDDEN
# push and pull share the rail scene; the support preload is the support model's bound, calibrated
# so that pressing alone does not win across the hidden ranges (docs/results.md, benchmark v0.3)
RAIL_CONFIG = TaskConfig(support_preload=8.0, yaw_range=30.0, pos_noise=0.05)

TASK_DEFAULTS: dict[str, TaskDefaults] = {
    "screw": TaskDefaults(TaskConfig(support_preload=8.0), (
        HiddenParam("thread_hand", 1.0, choices=(1.0, -1.0),
                    doc="+1 right-hand (tighten clockwise seen from above), -1 left-hand"),
        HiddenParam("torque_scale", 1.0, TORQUE_SCALE[0], TORQUE_SCALE[1], doc="thread friction torque / the catalog's"),
    ) + BASE_HIDDEN),
    "push": TaskDefaults(RAIL_CONFIG, RAIL_PRIOR),
    "pull": TaskDefaults(RAIL_CONFIG, RAIL_PRIOR),
    "pickup": TaskDefaults(
        TaskConfig(support_preload=2.0, max_rotation=8.0, max_translation=0.03, yaw_range=180.0), (
            # benchmark 0.4: a load heavy enough that the lift turns about the line between the two
            # grasps unless that line passes near it (calibration: docs/history/results-v0.4.md)
            HiddenParam("load_mass", 0.0, LOAD_MASS[0], LOAD_MASS[1], nominal_off_prior=True,
                        doc="the load's mass (kg; nominal: no load)"),
            HiddenParam("load_offset", 0.0, LOAD_OFFSET[0], LOAD_OFFSET[1], nominal_off_prior=True,
                        doc="how far from the centre the load sits / the half-extent"),
            HiddenParam("load_angle", 0.0, 0.0, 360.0, doc="its direction (deg, base frame)"),
            BASE_HIDDEN[1],
        ), fingers_radial=True, finger_start=PICKUP_FINGERS_OPEN),
}


def task_defaults(task: str) -> TaskDefaults:
    if task not in TASK_DEFAULTS:
        raise KeyError(f"unknown task {task!r}; valid: {', '.join(TASK_DEFAULTS)}")
    return TASK_DEFAULTS[task]


def departures_from_defaults(task: str, task_config: dict) -> dict:
    """The entries of a stored task config (as read back from JSON) that differ from `task`'s
    defaults: what a `--set` changed. {} for the defaults themselves."""
    import json

    default = json.loads(json.dumps(task_defaults(task).config.to_dict(), default=str))
    return {k: v for k, v in (task_config or {}).items() if default.get(k) != v}
