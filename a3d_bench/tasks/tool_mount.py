"""Where the tool arm stands and what its hand holds: the mount, the grasp and the following.

A mixin of `A3DSupportEnv`: the scene owns a `ToolArm` (sim/tool_arm.py) in `self.tool_arm`.
Tasks say where the tool grasps (`tool_grasp`), how the grasp moves (`tool_path`) and, if not the operated part, what it holds (`_held_pose`);
this mixin mounts the arm where the whole path is reachable, regrasps at every attempt's start
and keeps the hand on the held body.

Following is on demand where the arm is only seen: by default the arm collides with nothing, so
its joints during the operation change no physics; they are solved when something looks at the
arm (an observation, an RGB view, a render, its joint chain), from the held body's pose at that
moment. With `tool_arm_collisions` the arm is an obstacle and is solved at every control step.
"""
from __future__ import annotations

import numpy as np
import sapien

from ..sim.builders import actor_pose
from ..geometry import quat_to_mat

TOOL_CHAIN = ("panda_link0", "panda_link2", "panda_link3", "panda_link4", "panda_link5", "panda_link7",
              "panda_hand", "panda_hand_tcp")  # links whose origins trace the arm (1 and 6 coincide)
TOOL_MIN_REACH = 0.35                        # m, horizontal distance of the arm's base from its grasp
TOOL_CLEARANCE = 0.25                        # m between the base part's footprint and the arm's base
TOOL_MOUNT_STEPS = (0.0, 0.1, 0.2, -0.05)    # m added to that distance, tried in order
TOOL_MOUNT_HEIGHTS = (0.0, -0.15, 0.15)      # m, base height relative to the table top, in order
TOOL_TRACK_MAX_JUMP = 0.3                    # rad per control step, any joint (with arm collisions only)


class ToolArmMount:
    """Mixin: the tool arm's mount, grasp and following (needs `tool_arm`, `active`, `catalog`, `cfg`;
    `_contact` from SupportGripperExecution)."""

    def _mount_tool_arm(self):
        """Stand the tool arm where it reaches this episode's whole operation; grasp."""
        path = self.tool_path()
        h = self.tool_standoff(path[0])
        d0 = self._tool_mount_distance(path[0], h)
        self.tool_mounted = self.tool_arm.mount(path, h, [max(TOOL_MIN_REACH, d0 + s) for s in TOOL_MOUNT_STEPS],
                                                TOOL_MOUNT_HEIGHTS)
        self._grasp_with_tool()

    def tool_path(self) -> list[sapien.Pose]:
        """TCP waypoints of the operation, its start first (the mount must reach them all)."""
        return [self.tool_grasp()]

    def _grasp_with_tool(self):
        """(Re)grasp at the operation's start: remember the TCP in the held body's frame, reach it."""
        grasp = self.tool_grasp()
        self._grasp_in_held = self._held_pose().inv() * grasp
        self._tool_arm_stale = False
        self.tool_arm.reach(grasp)

    def _follow_with_tool(self):
        """Keep the hand on the held body (called every control step). A colliding arm is solved
        now and may not jump to another IK branch (it would sweep through the support gripper in
        one step); a non-colliding one only when next seen (`_sync_tool_arm`)."""
        if not self.cfg.tool_arm_collisions:
            self._tool_arm_stale = True
            return
        self.tool_arm.reach(self._held_pose() * self._grasp_in_held, max_jump=TOOL_TRACK_MAX_JUMP)

    def _sync_tool_arm(self):
        """Pose a non-colliding arm on the held body before anything renders or reads it."""
        if getattr(self, "_tool_arm_stale", False):
            self._tool_arm_stale = False
            self.tool_arm.reach(self._held_pose() * self._grasp_in_held)

    def _tool_touches_support(self) -> bool:
        """With `tool_arm_collisions`: whether the last physics step had the support gripper in
        contact with the tool arm (the attempt then stops, reason "arm_collision")."""
        if not self.cfg.tool_arm_collisions or self._hold_s is None:
            return False
        return self._contact(self.tool_arm.bodies)[0] > 0.0

    def _held_pose(self) -> sapien.Pose:
        """Pose of what the tool holds (the operated part; pick-up overrides)."""
        raw = actor_pose(self.active.operated)
        return sapien.Pose(p=raw[:3], q=raw[3:])

    def tool_grasp(self) -> sapien.Pose:
        """World TCP pose of the tool's grasp at the operation's start (subclasses)."""
        raise NotImplementedError

    def tool_standoff(self, grasp: sapien.Pose) -> np.ndarray:
        """Horizontal direction from the grasp to the arm's base: away from the base part's centre
        (the base frame's +x when the grasp is above the centre)."""
        lo, hi = self.catalog.part(self.active.spec.base_part).bounds()
        h = np.asarray(grasp.p) - self.world_from_base((lo + hi) / 2)
        h[2] = 0.0
        if np.linalg.norm(h) < 0.03:
            h = quat_to_mat(self.base_pose()[3:]) @ np.array([1.0, 0.0, 0.0])
            h[2] = 0.0
        return h / np.linalg.norm(h)

    def _tool_mount_distance(self, grasp: sapien.Pose, h: np.ndarray) -> float:
        """The first mount distance to try: the arm's base TOOL_CLEARANCE clear of the base part's footprint."""
        lo, hi = self.catalog.part(self.active.spec.base_part).bounds()
        R = quat_to_mat(self.base_pose()[3:])
        o = R.T @ (np.asarray(grasp.p) - self.base_pose()[:3])
        d = R.T @ h
        t_exit = np.inf
        for k in range(2):  # leave the footprint rectangle along d (slab method)
            if abs(d[k]) > 1e-9:
                t_exit = min(t_exit, max((lo[k] - o[k]) / d[k], (hi[k] - o[k]) / d[k]))
        t_exit = max(0.0, t_exit) if np.isfinite(t_exit) else 0.0
        return float(max(t_exit + TOOL_CLEARANCE, TOOL_MIN_REACH))

    def tool_arm_chain(self) -> np.ndarray:
        """(L, 3) world positions of the tool arm's links from its base to the TCP."""
        self._sync_tool_arm()
        return np.stack([self.tool.robot.links_map[n].pose.raw_pose[0, :3].numpy().astype(np.float64)
                         for n in TOOL_CHAIN])
