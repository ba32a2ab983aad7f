"""`A3D-PickUp-v4`: the tool grasps one side of an open container and lifts; the support gripper, a
Franka Hand (sim/hands.py: 70 N per finger, 80 mm stroke), must pinch another point of its rim or
handle and lift with it so the object rises level.

Task description: as above; the containers are catalog 2.0.0's open bodies (train: baskets;
validation: buckets, crates; test: pans with a handle loop, planters, tubs), every rim or handle
thin enough for the 80 mm hand. The lifted total stays within the two arms' rated payload (3 kg
each).

Randomizations. Visible: the assembly of the split's tier, its pose on the table, the tool's grasp
point. Hidden (benchmark 1.0, per episode, never observed; docs/protocol.md): a load inside the object,
  load_mass    its mass (kg),
  load_offset  how far from the centre it sits (fraction of the half-extent),
  load_angle   in which direction (deg, base frame);
  friction_scale  the object's and the table's friction.
The pinch of the support's fingers holds little torsion about the finger axis, so the object, held
at two points, turns about the line between them unless that line passes near the load: where the
load sits decides where the support must grasp (the far side of the tool's grasp only when the
load lies on that diameter), and a failed lift tilts toward the load's side of the grasp line.
The attempt's motion m is measured at the end of the lift, net of the tool's rise (the back-off
puts the object down level): the tilt is what a method's interaction context sees.

The tool's grasp is idealised as a ball joint (translations locked, rotations free) at the
coupling anchor, driven up at `op_speed` m/s by `amount` m. The support gripper approaches with
open fingers, closes them on the object (real finger contact and friction) and follows the
same lift. Alone, the object swings about the tool's grasp and tilts past the threshold.
Motion is judged relative to the lift: horizontal drift of the object's centre and its tilt.

Success conditions: the object rises by the lift (12 cm at 0.1 m/s) within 3 cm of drift and 8 deg
of tilt.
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
from ..sim.hands import FRANKA_HAND
from .defaults import PICKUP_FINGERS_OPEN, TASK_DEFAULTS


OPEN, CLOSED = PICKUP_FINGERS_OPEN, -0.01


@register_task("pickup")  # registers TASKS["pickup"], without the TimeLimit wrapper
class PickUpEnv(A3DSupportEnv):
    default_config = TASK_DEFAULTS["pickup"].config
    default_op_speed = 0.1  # m/s
    support_finger_start = TASK_DEFAULTS["pickup"].finger_start  # open fingers, closed on the object
    support_fingers_radial = TASK_DEFAULTS["pickup"].fingers_radial  # a rim grasp: one finger inside the wall
    hidden_prior = TASK_DEFAULTS["pickup"].hidden_prior
    support_hand = FRANKA_HAND  # benchmark 1.0: where fingers close, a Franka Hand (0.4: the spring)

    def _apply_task_hidden(self, hidden: dict) -> None:
        """The load as a point mass at its place, at the empty object's centre-of-mass height: the
        body's mass becomes m + L and its centre of mass the two's weighted mean; the inertia is the
        empty object's scaled by (m + L) / m (an approximation: the lift's torque about the grasp
        line, L g times the load's distance from it, is exact; only how fast it tilts is not)."""
        lo, hi = self.catalog.part(self.active.spec.base_part).bounds()
        half = (hi - lo)[:2] / 2
        a = np.deg2rad(hidden["load_angle"])
        place = hidden["load_offset"] * np.array([half[0] * np.cos(a), half[1] * np.sin(a), 0.0])
        mass, inertia, nominal = self._nominal_mass
        load = hidden["load_mass"]
        body = rigid_component(self.active.base)
        body.mass = mass + load
        body.inertia = inertia * (mass + load) / mass
        com = np.asarray(nominal.p) + place * load / (mass + load)
        body.cmass_local_pose = sapien.Pose(p=com.tolist(), q=nominal.q)

    def _load_task_objects(self):
        b = self.scene.create_actor_builder()
        b.add_sphere_collision(radius=0.005, is_trigger=True)  # a handle for the grasp joint, touches nothing
        b.initial_pose = sapien.Pose(p=[0, -3.0, 1.0])
        self.anchor = b.build_kinematic("tool_anchor")
        self._tool_joint = None
        self._lift_end_pose = None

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
        self._lift_end_pose = None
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
        self._grip_shift = np.zeros(3)  # where the hand settled along its finger axis (compliant close)
        if self._support_active:
            self._R = quat_to_mat(self.support.robot.pose.raw_pose[0].numpy()[3:])
            compliant = self.support_hand.compliant_close
            for k in range(int(0.3 * self.cfg.sim_freq)):
                f = OPEN + (CLOSED - OPEN) * min(1.0, (k + 1) / (0.2 * self.cfg.sim_freq))
                if compliant:  # the hand yields along its fingers (root y): it centres on the wall
                    self._grip_shift[1] = float(self.support.robot.get_qpos()[0, 1])
                self._set_gripper_targets(np.r_[np.array([0.0, 0.0, hold]) + self._grip_shift, np.zeros(3)], f)
                self.scene.step()
            if compliant:
                self._grip_shift[1] = float(self.support.robot.get_qpos()[0, 1])
        self._lift = 0.0

    def _centre_z(self) -> float:
        return float(self.world_from_base(self._centre_local())[2])

    def _support_targets(self, lift: float) -> np.ndarray:
        up_root = self._R.T @ np.array([0.0, 0.0, 1.0])
        return np.r_[np.array([0.0, 0.0, self._hold_s]) + self._grip_shift + lift * up_root, np.zeros(3)]

    def _operation_step(self, dt: float):
        self._lift = min(self._lift + self.op_speed * dt, self.goal_amount() * 1.02)
        self._anchor_pose = sapien.Pose(p=self._anchor_pose.p + np.array([0, 0, self.op_speed * dt]))
        set_kinematic_target(self.anchor, self._anchor_pose)
        if self._support_active:
            self._set_gripper_targets(self._support_targets(self._lift)[:6], CLOSED)

    def _end_operation(self):
        # the scored end pose: where the lift left the object, net of the tool's rise, so that a
        # failed lift's tilt is in the attempt's motion (the back-off puts the object down level)
        b = self.base_pose()
        self._lift_end_pose = np.r_[b[:3] - np.array([0.0, 0.0, self._lift]), b[3:]]

    def _scored_end_pose(self) -> np.ndarray:
        return self._lift_end_pose if self._lift_end_pose is not None else self.base_pose()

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
