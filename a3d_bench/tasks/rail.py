"""Shared mechanics of push and pull: the operated part (drawer box, sliding door) runs on rails.

The operated part is kinematic (held by the tool) and moves along the rail axis at
`op_speed` m/s. A D6 joint locks it to the base in every direction but the rail; the rail
axis has a velocity drive whose force limit is the rail friction, so the moving part drags
the free base along until something (the support) holds it.
"""
from __future__ import annotations

import numpy as np
import sapien

from ..sim.builders import actor_pose
from ..geometry import quat_to_mat
from ..sim.tool_arm import approach_pose, translated
from .base_env import A3DSupportEnv, Assembly
from .coupling import rail_joint, set_kinematic_target


class RailEnv(A3DSupportEnv):
    default_op_speed = 0.1  # m/s
    sign = 1.0              # +1: pull (out along the axis), -1: push (in)
    start_open = False      # push starts with the part pulled out by its travel

    def _make_coupling(self, a: Assembly):
        c = a.spec.coupling
        return rail_joint(self.scene, a.base, a.operated, c.axis, a.spec.operated_pos,
                          c.strength * self.cfg.strength_scale, 1.0 / self.cfg.sim_freq)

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

    def _operation_step(self, dt: float):
        self._op_pose = sapien.Pose(p=self._op_pose.p + self._dir * self.op_speed * dt, q=self._op_pose.q)
        set_kinematic_target(self.active.operated, self._op_pose)

    def _measure_progress(self) -> float:
        x = self._rail_position()
        return self.goal_amount() - x if self.start_open else x
