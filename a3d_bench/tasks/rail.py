"""Shared mechanics of push and pull: the operated part (drawer box, sliding door) runs on rails.

The operated part is kinematic (held by the tool) and moves along the rail axis at
`op_speed` m/s. A D6 joint locks it to the base in every direction but the rail and the rails'
play (the base's shift across the rail, limited, and its yaw about the carriage, a loose spring:
within the play the base turns about the support's contact); the rail axis has a velocity drive
whose force limit is the rail friction, so the moving part drags the free base along until
something (the support) holds it.

Hidden (benchmark v0.3, per episode, never observed; docs/protocol.md):
  rail_friction_scale  the rail friction relative to the catalog's;
  rail_asymmetry       signed: one rail drags harder than the other, a yaw torque on the base of
                       rail_asymmetry x rail friction x the base's half-width, its side (sign) unknown;
                       a block on the wrong side of the face lets the base turn about it;
  mass_scale, friction_scale  the base's mass and the base/table friction.
The operated part's mass has no effect here (the tool drives it kinematically), so it is not drawn.
"""
from __future__ import annotations

import numpy as np
import sapien

from ..sim.builders import actor_pose
from ..geometry import quat_to_mat
from ..sim.tool_arm import approach_pose, translated
from .base_env import A3DSupportEnv, Assembly
from ..sim.builders import rigid_component
from .coupling import rail_joint, set_kinematic_target, set_rail_friction
from .defaults import RAIL_PRIOR

# The rails' play (wooden runners, a drawer loose in its opening). Within it the base turns about
# whatever holds it (the support's contact), not about the carriage, so the support's side against
# the hidden asymmetry decides; a stiff carriage (the v0.3 draft: no lateral play, 20 N m / rad)
# let the support's contact friction hold any yaw and the side did not matter (docs/results.md).
RAIL_YAW_STIFFNESS = 0.5   # N m / rad: the base's yaw about the carriage
RAIL_LATERAL_PLAY = 0.015  # m: the base's shift across the rail, either way


class RailEnv(A3DSupportEnv):
    default_op_speed = 0.1  # m/s
    sign = 1.0              # +1: pull (out along the axis), -1: push (in)
    start_open = False      # push starts with the part pulled out by its travel
    hidden_prior = RAIL_PRIOR

    def _make_coupling(self, a: Assembly):
        c = a.spec.coupling
        return rail_joint(self.scene, a.base, a.operated, c.axis, a.spec.operated_pos,
                          c.strength * self.cfg.strength_scale, 1.0 / self.cfg.sim_freq, RAIL_YAW_STIFFNESS,
                          RAIL_LATERAL_PLAY)

    def _rail_force(self) -> float:
        return self.active.spec.coupling.strength * self.cfg.strength_scale * self.hidden["rail_friction_scale"]

    def _apply_task_hidden(self, hidden: dict) -> None:
        set_rail_friction(self.active.joint, self._rail_force(), 1.0 / self.cfg.sim_freq)

    def _half_width(self) -> float:
        """The base's half extent across the rail, horizontally (m)."""
        lo, hi = self.catalog.part(self.active.spec.base_part).bounds()
        lateral = np.cross([0.0, 0.0, 1.0], self.active.spec.coupling.axis)
        return 0.5 * float(np.abs(lateral) @ (hi - lo))

    def _axis_world(self) -> np.ndarray:
        return quat_to_mat(self.base_pose()[3:]) @ np.asarray(self.active.spec.coupling.axis)

    def operation_direction(self) -> np.ndarray:
        return self.sign * self._axis_world()

    def tool_grasp(self) -> sapien.Pose:
        """The tool hand on the handle, approaching the part's front face, fingers horizontal."""
        a = self.active
        handle = np.asarray(a.spec.coupling.anchor) - np.asarray(a.spec.operated_pos)  # in the part's frame
        p = self._held_pose() * sapien.Pose(p=handle.tolist())
        axis = self._axis_world()
        return approach_pose(p.p, -axis, np.cross([0.0, 0.0, 1.0], axis))

    def tool_standoff(self, grasp: sapien.Pose) -> np.ndarray:
        """The arm stands in front of the part, out along the rail."""
        h = self._axis_world().copy()
        h[2] = 0.0
        return h / np.linalg.norm(h)

    def tool_path(self) -> list[sapien.Pose]:
        start = self.tool_grasp()
        shift = self.operation_direction() * self.goal_amount()
        return [start, translated(start, shift)]

    def _rail_position(self) -> float:
        """Operated part's offset from its closed position along the rail, in the base frame (m)."""
        b = self.base_pose()
        o = actor_pose(self.active.operated)
        local = quat_to_mat(b[3:]).T @ (o[:3] - b[:3]) - np.asarray(self.active.spec.operated_pos)
        return float(local @ np.asarray(self.active.spec.coupling.axis))

    def _operated_start_local(self) -> np.ndarray:
        a = self.active
        offset = np.asarray(a.spec.operated_pos)
        if self.start_open:
            offset = offset + a.spec.coupling.amount * np.asarray(a.spec.coupling.axis)
        return offset

    def _begin_operation(self):
        raw = actor_pose(self.active.operated)
        self._op_pose = sapien.Pose(p=raw[:3], q=raw[3:])
        self._dir = self.operation_direction()
        self._yaw_torque = np.array([0.0, 0.0, self.hidden["rail_asymmetry"] * self._rail_force() * self._half_width()])
        self._base_body = rigid_component(self.active.base)  # looked up once, not at every physics step

    def _operation_step(self, dt: float):
        self._op_pose = sapien.Pose(p=self._op_pose.p + self._dir * self.op_speed * dt, q=self._op_pose.q)
        set_kinematic_target(self.active.operated, self._op_pose)
        self._base_body.add_force_torque(np.zeros(3), self._yaw_torque)

    def _measure_progress(self) -> float:
        x = self._rail_position()
        return self.goal_amount() - x if self.start_open else x
