"""How the support gripper executes u = (p_sp, R): start pose, approach, preload, hold, park.

A mixin of `A3DSupportEnv` (steps 1-2 of an attempt, tasks/base_env.py): the floating gripper
is placed `support_clearance` off p_sp along d, a start pose in contact with the scene is
refused ("collision", with the parts restored), then the root PD target moves along -d until
the contact force reaches `support_preload` and holds there. Needs `support`, `cfg`, `active`,
`tool_arm`, `scene` and the joint/body lists that `_after_reconfigure` collects.
"""
from __future__ import annotations

import numpy as np
import sapien
import torch

from ..geometry import mat_to_quat
from ..sim.builders import rigid_component, static_component
from ..sim.support_gripper import TCP_OFFSET
from .support import InvalidAction, SupportAction

GRIPPER_PARK = sapien.Pose(p=[0.0, -2.5, 1.0])  # off the table, outside every camera's view
START_CONTACT_N = 1e-3  # a start pose with more contact force than this is refused ("collision")


class SupportGripperExecution:
    """Mixin: the support gripper's park pose, drive targets, contact sensing and approach."""
    support_finger_start = 0.0  # finger opening (m) at the start pose: closed fingers press; pick-up opens them
    support_fingers_radial = False  # True: the protocol opens the fingers across the wall (methods/base.py)

    def _park_gripper(self):
        self.support.robot.set_root_pose(GRIPPER_PARK)
        self.support.robot.set_qpos(torch.zeros(1, len(self._root_joints) + len(self._finger_joints)))
        self.support.robot.set_qvel(torch.zeros(1, len(self._root_joints) + len(self._finger_joints)))
        self._set_gripper_targets(np.zeros(6), 0.0)

    def _set_gripper_targets(self, root6: np.ndarray, finger: float):
        # straight to the PhysX joints: ManiSkill's batched setter costs ~0.1 ms per call and this
        # runs at every physics step of an approach or a lift
        for joint, target in zip(self._gripper_px_joints, (*root6, finger, finger)):
            joint.set_drive_target(float(target))

    def _contact(self, others: set) -> tuple[float, str]:
        """Total contact force (N) between the gripper and `others` (components), and the first name."""
        total, name = 0.0, ""
        dt = 1.0 / self.cfg.sim_freq
        for c in self.scene.get_contacts():
            b0, b1 = c.bodies
            if b0 in self._gripper_bodies and b1 in others:
                other = b1
            elif b1 in self._gripper_bodies and b0 in others:
                other = b0
            else:
                continue
            f = float(np.linalg.norm(np.sum([p.impulse for p in c.points], axis=0))) / dt if c.points else 0.0
            if f > 0 and not name:
                name = other.entity.name
            total += f
        return total, name

    def _scene_bodies(self) -> set:
        bodies = {rigid_component(self.active.base)}
        if self.active.operated is not None:
            bodies.add(rigid_component(self.active.operated))
        bodies.add(static_component(self.scene.actors["table"]))
        if self.cfg.tool_arm_collisions:
            bodies |= self.tool_arm.bodies
        return bodies

    def _place_at_start(self, act: SupportAction) -> tuple[float, str, dict]:
        """Put the gripper at u's start pose and step once: (contact force, first body touched, the
        state before), the state for the caller to restore if the pose is refused."""
        z = act.rotation[:, 2]
        tcp_start = act.point - self.cfg.support_clearance * z
        hand = tcp_start - TCP_OFFSET * z
        if hand[2] < 0.02 or tcp_start[2] < 0.0:
            raise InvalidAction("unreachable", "the gripper would start below the table (approach from below)")
        before = self.get_state_dict()  # a colliding start pose must not push the parts around
        self.support.robot.set_root_pose(sapien.Pose(p=hand.tolist(), q=mat_to_quat(act.rotation).tolist()))
        finger = self.support_finger_start
        n = len(self._root_joints) + len(self._finger_joints)
        self.support.robot.set_qpos(torch.as_tensor(np.r_[np.zeros(6), finger, finger][None], dtype=torch.float32))
        self.support.robot.set_qvel(torch.zeros(1, n))
        self._set_gripper_targets(np.zeros(6), finger)
        self.scene.step()
        f0, who = self._contact(self._scene_bodies())
        return f0, who, before

    def start_pose_refusal(self, act: SupportAction) -> str:
        """Why the executor would refuse u's start pose ("collision", "unreachable"), or "" if it
        would not; a dry run: the scene is restored either way."""
        try:
            f0, _, before = self._place_at_start(act)
        except InvalidAction as e:
            return e.reason
        self.set_state_dict(before)
        return "collision" if f0 > START_CONTACT_N else ""

    def _execute_support(self, act: SupportAction) -> tuple[float, str]:
        cfg = self.cfg
        finger = self.support_finger_start
        f0, who, before = self._place_at_start(act)
        if f0 > START_CONTACT_N:
            self.set_state_dict(before)
            raise InvalidAction("collision", f"the gripper's start pose collides with {who}")
        bodies = self._scene_bodies()
        per_step = cfg.support_speed / cfg.sim_freq
        s_max = cfg.support_clearance + cfg.support_max_overshoot
        s, force, touched = 0.0, 0.0, ""
        substeps = cfg.sim_freq // cfg.control_freq
        while s < s_max:
            for _ in range(substeps):
                s = min(s + per_step, s_max)
                self._set_gripper_targets(np.array([0, 0, s, 0, 0, 0]), finger)
                self.scene.step()
            self._control_step_done()
            force, who = self._contact(bodies)
            if who and not touched:
                touched = who
            if force >= cfg.support_preload:
                break
        # hold where the hand is now plus the preload's spring compression
        q = self.support.robot.get_qpos()[0].numpy()
        hold = q[2] + cfg.support_preload / cfg.support_stiffness
        self._hold_s = hold
        self._set_gripper_targets(np.array([0, 0, hold, 0, 0, 0]), finger)
        for _ in range(int(cfg.settle_time * cfg.sim_freq)):
            self.scene.step()
        force, _ = self._contact(bodies)
        return force, touched
