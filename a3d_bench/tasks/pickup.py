"""`A3D-PickUp-v2`: the tool grasps one side of an object and lifts; the support gripper must grasp
another point and lift with it so the object rises level.

Hidden (benchmark v0.3, per episode, never observed; docs/protocol.md): a load inside the object:
  com_offset  its centre of mass moved horizontally by this fraction of the half-extent,
  com_angle   in this direction (deg, base frame), so a two-point lift tilts toward a side the
              cloud does not show unless the support is on the load's side of the tool's grasp;
  mass_scale  the object's mass (and inertia); friction_scale  the object's and the table's friction.

The tool's grasp is idealised as a ball joint (translations locked, rotations free) at the
coupling anchor, driven up at `op_speed` m/s by `amount` m. The support gripper approaches with
open fingers, closes them on the object (real finger contact and friction) and follows the
same lift. Alone, the object swings about the tool's grasp and tilts past the threshold.
Motion is judged relative to the lift: horizontal drift of the object's centre and its tilt.
"""
from __future__ import annotations

import numpy as np
import sapien

from ..sim.builders import actor_pose
from ..geometry import pose_to_mat, quat_to_mat
from ..sim.tool_arm import approach_pose, translated
from .base_env import A3DSupportEnv
from .registration import register_task
from ..sim.builders import rigid_component
from .coupling import ball_joint, remove_joint, set_kinematic_target
from .defaults import PICKUP_FINGERS_OPEN, TASK_DEFAULTS


OPEN, CLOSED = PICKUP_FINGERS_OPEN, -0.01


@register_task("pickup")  # registers TASKS["pickup"], without the TimeLimit wrapper
class PickUpEnv(A3DSupportEnv):
    default_config = TASK_DEFAULTS["pickup"].config
    default_op_speed = 0.1  # m/s
    support_finger_start = TASK_DEFAULTS["pickup"].finger_start  # open fingers, closed on the object
    support_fingers_radial = TASK_DEFAULTS["pickup"].fingers_radial  # a rim grasp: one finger inside the wall
    hidden_prior = TASK_DEFAULTS["pickup"].hidden_prior

    def _apply_task_hidden(self, hidden: dict) -> None:
        lo, hi = self.catalog.part(self.active.spec.base_part).bounds()
        half = (hi - lo)[:2] / 2
        a = np.deg2rad(hidden["com_angle"])
        shift = hidden["com_offset"] * np.array([half[0] * np.cos(a), half[1] * np.sin(a), 0.0])
        nominal = self._nominal_mass[2]
        rigid_component(self.active.base).cmass_local_pose = sapien.Pose(p=(nominal.p + shift).tolist(), q=nominal.q)

    def _load_task_objects(self):
        b = self.scene.create_actor_builder()
        b.add_sphere_collision(radius=0.005, is_trigger=True)  # a handle for the grasp joint, touches nothing
        b.initial_pose = sapien.Pose(p=[0, -3.0, 1.0])
        self.anchor = b.build_kinematic("tool_anchor")
        self._tool_joint = None
        self._lifting = False

    def operation_direction(self) -> np.ndarray:
        return np.array([0.0, 0.0, 1.0])

    def tool_state(self) -> np.ndarray:
        return actor_pose(self.anchor)

    def tool_grasp(self) -> sapien.Pose:
        """The tool hand on the rim at p_op from above, fingers across the rim."""
        axis = quat_to_mat(self.base_pose()[3:]) @ np.asarray(self.active.spec.coupling.axis)
        return approach_pose(self.operation_point(), [0.0, 0.0, -1.0], axis)

    def tool_path(self) -> list[sapien.Pose]:
        start = self.tool_grasp()
        return [start, translated(start, [0.0, 0.0, self.goal_amount()])]

    def _held_pose(self) -> sapien.Pose:
        if self._tool_joint is not None:  # lifting: the hand carries the grasp anchor
            raw = actor_pose(self.anchor)
            return sapien.Pose(p=raw[:3], q=raw[3:])
        return sapien.Pose(p=self.operation_point().tolist())

    def _centre_local(self) -> np.ndarray:
        lo, hi = self.catalog.part(self.active.spec.base_part).bounds()
        return (lo + hi) / 2

    def _init_operation(self):
        self._release_tool()
        self.anchor.set_pose(sapien.Pose(p=[0, -3.0, 1.0]))

    def _release_tool(self):
        if self._tool_joint is not None:
            remove_joint(self._tool_joint)
            self._tool_joint = None

    def _deviation(self, start: np.ndarray, cur: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The base's motion net of the commanded lift: (3,) translation and (3, 3) rotation."""
        c = self._centre_local()
        T0, T1 = pose_to_mat(start), pose_to_mat(cur)
        d = (T1[:3, :3] @ c + T1[:3, 3]) - (T0[:3, :3] @ c + T0[:3, 3])
        d[2] -= self.progress
        return d, T0[:3, :3].T @ T1[:3, :3]

    def _begin_operation(self):
        p = self.operation_point()
        self._anchor_pose = sapien.Pose(p=p.tolist())
        self.anchor.set_pose(self._anchor_pose)
        b = self.base_pose()
        local = quat_to_mat(b[3:]).T @ (p - b[:3])
        self._tool_joint = ball_joint(self.scene, self.anchor, sapien.Pose(), self.active.base,
                                      sapien.Pose(p=local.tolist()))
        self._start_centre_z = self._centre_z()
        # close the support's fingers on the object before lifting
        hold = self._hold_s
        self._support_active = hold is not None
        if self._support_active:
            self._R = quat_to_mat(self.support.robot.pose.raw_pose[0].numpy()[3:])
            for k in range(int(0.3 * self.cfg.sim_freq)):
                f = OPEN + (CLOSED - OPEN) * min(1.0, (k + 1) / (0.2 * self.cfg.sim_freq))
                self._set_gripper_targets(np.array([0, 0, hold, 0, 0, 0]), f)
                self.scene.step()
        self._lift = 0.0

    def _centre_z(self) -> float:
        return float(self.world_from_base(self._centre_local())[2])

    def _support_targets(self, lift: float) -> np.ndarray:
        up_root = self._R.T @ np.array([0.0, 0.0, 1.0])
        return np.r_[np.array([0.0, 0.0, self._hold_s]) + lift * up_root, np.zeros(3)]

    def _operation_step(self, dt: float):
        self._lift = min(self._lift + self.op_speed * dt, self.goal_amount() * 1.02)
        self._anchor_pose = sapien.Pose(p=self._anchor_pose.p + np.array([0, 0, self.op_speed * dt]))
        set_kinematic_target(self.anchor, self._anchor_pose)
        if self._support_active:
            self._set_gripper_targets(self._support_targets(self._lift)[:6], CLOSED)

    def _measure_progress(self) -> float:
        return max(0.0, self._centre_z() - self._start_centre_z)

    def _back_off(self):
        """Lower the object back onto the table, then let go with both hands."""
        steps = int(self._lift / self.op_speed * self.cfg.sim_freq) + 1
        for k in range(steps):
            self._lift = max(0.0, self._lift - self.op_speed / self.cfg.sim_freq)
            self._anchor_pose = sapien.Pose(p=self._anchor_pose.p - np.array([0, 0, self.op_speed / self.cfg.sim_freq]))
            set_kinematic_target(self.anchor, self._anchor_pose)
            if self._support_active:
                self._set_gripper_targets(self._support_targets(self._lift)[:6], CLOSED)
            self.scene.step()
            if k % (self.cfg.sim_freq // self.cfg.control_freq) == 0:
                self._follow_with_tool()
        self._release_tool()
        self._support_active = False
