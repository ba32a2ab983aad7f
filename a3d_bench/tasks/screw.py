"""`A3D-Screw-v4`: the tool turns a leg (or bulb) in its hole; thread friction drags the base round.

Task description: the operated part is kinematic (held by the tool) and turns about the screw
axis at `op_speed` deg/s in the direction that tightens its thread. A D6 joint pins the base to
the axis; the twist has a velocity drive with force limit = thread torque, a slip clutch. An
unsupported base spins with the leg; a support must hold the base so the leg turns in the hole.

Randomizations: visible: the assembly (desk/table/stool/... and hole), the base's yaw and position.
Hidden (benchmark 1.0, drawn per episode, never observed; docs/protocol.md):
  thread_hand     +1 right-hand thread (tightening turns the leg clockwise seen from above) or -1
                  left-hand; the base is dragged the same way, so a hand that blocks the base from
                  the side holds only for one of the two;
  torque_scale    the thread friction torque relative to the catalog's (and never below 1.5 x the
                  episode's table-friction torque: an unsupported base always spins);
  mass_scale      the base's mass (and inertia);
  friction_scale  the base's and the table's friction.

Success conditions: the leg turns by the coupling's full angle relative to the base (goal
tolerance) while the base moves less than max_translation and max_rotation.
"""
from __future__ import annotations

import numpy as np
import sapien

from ..sim.builders import actor_pose
from ..geometry import quat_to_mat
from ..sim.tool_arm import approach_pose
from .base_env import A3DSupportEnv, Assembly
from .registration import register_task
from .coupling import screw_joint, set_kinematic_target, set_twist_friction
from .defaults import TASK_DEFAULTS, UNSUPPORTED_SPIN

# the catalog's thread torque is 3 x the base's nominal table-friction torque (parts/furniture/)
THREAD_OVER_TABLE = 3.0

GRASP_BELOW_TOP = 0.02  # m: the tool hand holds the leg this far below its free end


@register_task("screw")  # registers TASKS["screw"], without the TimeLimit wrapper
class ScrewEnv(A3DSupportEnv):
    # the preload is the support model's bound: calibrated so that pressing alone does not win
    # across the hidden torque range (docs/results.md, benchmark v0.3)
    default_config = TASK_DEFAULTS["screw"].config
    default_op_speed = 180.0  # deg/s
    hidden_prior = TASK_DEFAULTS["screw"].hidden_prior

    def _make_coupling(self, a: Assembly):
        c = a.spec.coupling
        return screw_joint(self.scene, a.base, a.operated, c.anchor, c.axis, a.spec.operated_pos,
                           c.strength * self.cfg.strength_scale, 1.0 / self.cfg.sim_freq)

    def _apply_task_hidden(self, hidden: dict) -> None:
        """The thread torque: the catalog's x torque_scale, and at least UNSUPPORTED_SPIN x this
        episode's table-friction torque (the catalog's / THREAD_OVER_TABLE, x friction_scale x
        mass_scale), so that nothing holds an unsupported base. `hidden["torque_scale"]` becomes the
        scale applied, so every label (result rows, datasets, `privileged`) is what the physics did."""
        c = self.active.spec.coupling
        table = hidden.get("friction_scale", 1.0) * hidden.get("mass_scale", 1.0) / THREAD_OVER_TABLE
        scale = max(hidden["torque_scale"], UNSUPPORTED_SPIN * table)
        hidden["torque_scale"] = scale
        set_twist_friction(self.active.joint, c.strength * self.cfg.strength_scale * scale, 1.0 / self.cfg.sim_freq)

    @property
    def hand(self) -> float:
        return self.hidden["thread_hand"]

    def operation_direction(self) -> np.ndarray:
        """The leg's angular velocity direction: -axis for a right-hand thread, +axis for a left."""
        return -self.hand * (quat_to_mat(self.base_pose()[3:]) @ np.asarray(self.active.spec.coupling.axis))

    def tool_grasp(self) -> sapien.Pose:
        """The tool hand on the operated part's free end, approaching along the screw axis."""
        a = self.active
        axis = np.asarray(a.spec.coupling.axis, dtype=np.float64)
        lo, hi = self.catalog.part(a.spec.operated_part).bounds()
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        centre = (lo + hi) / 2
        end = centre + axis * (float((corners @ axis).max() - centre @ axis) - GRASP_BELOW_TOP)
        tip = self._held_pose() * sapien.Pose(p=end.tolist())
        axis_world = quat_to_mat(self.base_pose()[3:]) @ axis
        side = quat_to_mat(self.base_pose()[3:]) @ np.array([1.0, 0.0, 0.0])
        return approach_pose(tip.p, -axis_world, side)

    def _task_state(self):
        return self._prev_rel

    def _restore_task_state(self, state) -> None:
        self._prev_rel = state

    def _init_operation(self):
        super()._init_operation()
        self._prev_rel = 0.0

    def _relative_angle(self) -> float:
        """Leg rotation about the base-frame screw axis (z), relative to the base, in deg."""
        Rb = quat_to_mat(self.base_pose()[3:])
        Rl = quat_to_mat(actor_pose(self.active.operated)[3:])
        rel = Rb.T @ Rl
        return float(np.degrees(np.arctan2(rel[1, 0], rel[0, 0])))

    def _begin_operation(self):
        raw = actor_pose(self.active.operated)
        self._leg_pose = sapien.Pose(p=raw[:3], q=raw[3:])
        self._axis_world = quat_to_mat(self.base_pose()[3:]) @ np.asarray(self.active.spec.coupling.axis)
        self._prev_rel = self._relative_angle()

    def _operation_step(self, dt: float):
        ang = -self.hand * np.deg2rad(self.op_speed) * dt  # tighten: clockwise about +axis if right-hand
        q = [np.cos(ang / 2), *(np.sin(ang / 2) * self._axis_world)]
        self._leg_pose = sapien.Pose(p=self._leg_pose.p, q=(sapien.Pose(q=q) * sapien.Pose(q=self._leg_pose.q)).q)
        set_kinematic_target(self.active.operated, self._leg_pose)

    def _measure_progress(self) -> float:
        cur = self._relative_angle()
        delta = (cur - self._prev_rel + 180.0) % 360.0 - 180.0
        self._prev_rel = cur
        return self.progress - self.hand * delta  # right-hand tightening turns the leg negatively
