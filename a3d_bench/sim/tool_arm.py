"""The Panda tool arm: mounted facing the operation, its TCP kept on the grasp by inverse kinematics.

The benchmark idealises the tool's grasp: the operated part (or the pick-up anchor) is driven
kinematically along the operation. The arm follows that grasp kinematically: at every control
step its joint positions are set from an IK solve (SAPIEN's Pinocchio model, warm-started from
the current joints), so it stands where a real tool arm would stand and occludes the cameras
as one would. The arm never collides with the furniture or the table (the
idealised grasp overlaps the part, and the arm carries no load: the forces on the base come
from the couplings). With `collide_with_support` (TaskConfig.tool_arm_collisions) its links
collide with the support gripper: a support pose inside the arm is a "collision", the arm moves
continuously (no jump to another IK branch) and the operation stops when it touches the support
("arm_collision", tasks/tool_mount.py). Off by default: the observation
holds only the furniture, so methods cannot see the arm (see docs/design.md).

The Panda hand is symmetric under a half turn about its approach axis, so a target that
would drive joint 7 past its limit (screwing turns a leg by up to 370 deg) is re-grasped
half a turn round: the hand lets go and grasps again, as a real arm regrasps a screw.
"""
from __future__ import annotations

import math

import numpy as np
import sapien
import torch

from ..geometry import mat_to_quat, quat_difference_rotvec, quat_to_mat

TCP_LINK = "panda_hand_tcp"
ARM_JOINTS = 7
FINGER_HOLD = 0.02  # m per finger: a closed-on-the-part look; the grasp itself is idealised
# collision group bits (PhysX filter: shapes collide when (a.g0 & b.g1) or (b.g0 & a.g1))
WORLD_BIT = 1
ARM_BIT = 2
HALF_TURN = sapien.Pose(q=[0.0, 0.0, 0.0, 1.0])  # 180 deg about the TCP's z (approach) axis
IK_ITERATIONS = 200
IK_POS_TOL, IK_ROT_TOL = 1e-3, 1e-2  # m, rad
IK_DAMPING = 1e-3
IK_MAX_STEP = 0.2  # rad per iteration
IK_RANDOM_SEEDS = 24
IK_STALL, IK_STALL_GAIN = 10, 1e-4  # give up when 10 iterations gain < 0.1 mm
# A warm-started solution that moves the joints less than this (summed, rad) is the nearest one
# when it solves the one of (target, half-turn twin) nearer the current hand orientation (at most
# pi/2 away): the other is at least pi/2 away and the hand turns at most sum(|dq|), so it is not tried.
TWIN_SKIP = np.pi / 2
_DAMP6 = IK_DAMPING * np.eye(6)


def _shapes(links):
    for link in links:
        for body in link._objs:
            yield from body.collision_shapes


def set_collision_bits(links, member: int, collides_with: int) -> None:
    """Put every collision shape of `links` in group `member`, colliding with `collides_with`."""
    for shape in _shapes(links):
        g = list(shape.get_collision_groups())
        g[0], g[1] = member, collides_with
        shape.set_collision_groups(g)


class ToolArm:
    """One Panda articulation used as the tool arm of the current scene (rebuilt every episode)."""

    def __init__(self, agent, collide_with_support: bool = False, pinocchio=None):
        """`pinocchio`: a kinematic model made earlier for the same robot (the scene is rebuilt at
        every reset; the model depends only on the URDF, so an env makes it once)."""
        self.robot = agent.robot
        self._art = self.robot._objs[0]
        self._pin = pinocchio if pinocchio is not None else self._art.create_pinocchio_model()
        names = [link.name for link in self.robot.get_links()]
        self._tcp = names.index(TCP_LINK)
        joints = self.robot.get_active_joints()
        self._joints = joints
        self._limits = np.array([j.get_limits()[0] for j in joints[:ARM_JOINTS]], dtype=np.float64)
        self._rest = agent.keyframes["rest"].qpos.astype(np.float64).copy()
        self._rest[ARM_JOINTS:] = FINGER_HOLD
        self._q = self._rest.copy()
        rng = np.random.default_rng(0)  # fixed: the same seeds in every episode (determinism)
        self._seeds = [self._rest] + [np.r_[rng.uniform(self._limits[:, 0], self._limits[:, 1]),
                                            self._rest[ARM_JOINTS:]] for _ in range(IK_RANDOM_SEEDS)]
        self.ik_failures = 0
        for link in self._art.links:
            link.disable_gravity = True  # it is posed, never carried by its drives
        if collide_with_support:
            set_collision_bits(self.robot.get_links(), ARM_BIT, ARM_BIT)
        else:  # a pose, not an obstacle: it collides with nothing
            set_collision_bits(self.robot.get_links(), 0, 0)

    @property
    def bodies(self) -> set:
        """The arm's PhysX link components (to find contacts with the support gripper)."""
        return set(self._art.links)

    def mount(self, waypoints: list[sapien.Pose], standoff: np.ndarray, distances, heights) -> bool:
        """Stand the arm's base facing the grasp along the horizontal `standoff` direction: the
        first (height, distance) in the given orders from which every TCP waypoint of the
        operation (its start first) is reachable. The base may sit below the table top (an arm
        mounted beside the work table); it never collides with it. Returns False, leaving the
        arm at the first candidate, when none works."""
        h = np.asarray(standoff, dtype=np.float64)
        h = h / np.linalg.norm(h)
        yaw = float(np.arctan2(-h[1], -h[0]))
        q = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        grasp = np.asarray(waypoints[0].p)
        first = None
        for z in heights:
            for d in distances:
                pose = sapien.Pose(p=[*(grasp[:2] + d * h[:2]), z], q=q)
                first = first or pose
                self.robot.set_root_pose(pose)
                self._q = self._rest.copy()
                sol = None
                for w in waypoints[::-1]:  # the start last: its solution is where the arm stands
                    sol = self.solve(w)
                    if sol is None:
                        break
                if sol is not None:
                    self._q = sol  # what reach(start) would solve again from the same warm start
                    return True
        self.robot.set_root_pose(first)
        self._q = self._rest.copy()
        return False

    def solve(self, target: sapien.Pose) -> np.ndarray | None:
        """Joint positions putting the TCP on `target` (world), or None when out of reach.

        Tries the target and its half-turn twin warm-started from the current joints (the usual
        case: the grasp moved a little since the last control step), else from a fixed set of
        seeds (the rest pose, then random in-limit configurations), and keeps the solution
        nearest the current joints."""
        to_root = self._art.root_pose.inv()
        best, best_cost = None, np.inf
        for k, seed in enumerate((self._q, *self._seeds)):
            pair = (target, target * HALF_TURN)
            if k == 0 and self._nearer_is_twin(to_root, pair):
                pair = pair[::-1]
            for j, t in enumerate(pair):
                q = self._clamped_ik(to_root * t, seed)
                if q is None:
                    continue
                cost = float(np.abs(q[:ARM_JOINTS] - self._q[:ARM_JOINTS]).sum())
                if cost < best_cost:
                    best, best_cost = q, cost
                if k == 0 and j == 0 and cost < TWIN_SKIP:
                    return best
            if best is not None:
                return best
        return None

    def _nearer_is_twin(self, to_root: sapien.Pose, pair) -> bool:
        """Whether the current TCP's orientation is nearer the half-turn twin than the target."""
        self._pin.compute_forward_kinematics(self._q)
        R = quat_to_mat(np.asarray(self._pin.get_link_pose(self._tcp).q))
        a, b = (float(np.trace(quat_to_mat(np.asarray((to_root * t).q)).T @ R)) for t in pair)
        return b > a  # larger trace = smaller rotation angle

    def _clamped_ik(self, target: sapien.Pose, seed: np.ndarray) -> np.ndarray | None:
        """Damped least squares on the TCP (root frame), clamping to the joint limits at every
        step (Pinocchio's own solver ignores them). Orientation error = the rotation vector of
        q_target * q_current^-1, from the quaternions (scalar maths: an iteration is ~40 us, most of
        it numpy's per-call overhead)."""
        q = seed.copy()
        lo, hi = self._limits[:, 0], self._limits[:, 1]
        q_t = tuple(float(v) for v in target.q)
        p_t = np.asarray(target.p, dtype=np.float64)
        history = []
        for it in range(IK_ITERATIONS):
            self._pin.compute_forward_kinematics(q)
            cur = self._pin.get_link_pose(self._tcp)
            p = np.asarray(cur.p, dtype=np.float64)
            e_p = p_t - p
            e_r = quat_difference_rotvec(q_t, tuple(float(v) for v in cur.q))
            n_p, n_r = math.sqrt(float(e_p @ e_p)), math.sqrt(float(e_r @ e_r))
            if n_p < IK_POS_TOL and n_r < IK_ROT_TOL:
                return q
            history.append(n_p + 0.1 * n_r)
            if it >= 2 * IK_STALL and history[-IK_STALL - 1] - history[-1] < IK_STALL_GAIN:
                return None  # stuck against the limits or out of reach: let the next seed try
            self._pin.compute_full_jacobian(q)
            A = self._pin.get_link_jacobian(self._tcp, local=False)[:, :ARM_JOINTS].astype(np.float64)
            w = A[3:]
            # spatial twist -> the TCP point's velocity: v_p = v - p x w
            A[0] -= p[1] * w[2] - p[2] * w[1]
            A[1] -= p[2] * w[0] - p[0] * w[2]
            A[2] -= p[0] * w[1] - p[1] * w[0]
            dq = A.T @ np.linalg.solve(A @ A.T + _DAMP6, np.concatenate([e_p, e_r]))
            dq *= min(1.0, IK_MAX_STEP / max(float(np.abs(dq).max()), 1e-12))  # small steps stay in the basin
            q[:ARM_JOINTS] = np.minimum(np.maximum(q[:ARM_JOINTS] + dq, lo), hi)
        return None

    def reach(self, target: sapien.Pose, max_jump: float | None = None) -> bool:
        """Pose the arm on `target`; on failure the arm keeps its last pose and the miss is counted.
        `max_jump` (rad): refuse (as a failure) a solution moving any joint further than this, so a
        colliding arm moves continuously instead of teleporting to another IK branch."""
        q = self.solve(target)
        if q is not None and max_jump is not None and np.abs(q[:ARM_JOINTS] - self._q[:ARM_JOINTS]).max() > max_jump:
            q = None
        if q is None:
            self.ik_failures += 1
            return False
        q[ARM_JOINTS:] = FINGER_HOLD
        self._q = q
        self._apply()
        return True

    def _apply(self) -> None:
        q = torch.as_tensor(self._q[None], dtype=torch.float32)
        self.robot.set_qpos(q)
        self.robot.set_qvel(torch.zeros_like(q))
        self.robot.set_joint_drive_targets(q, self._joints)

    def tcp_pose(self) -> np.ndarray:
        """(7,) world pose of the TCP (p, q wxyz)."""
        return self.robot.links_map[TCP_LINK].pose.raw_pose[0].numpy().astype(np.float64)


def translated(pose: sapien.Pose, offset) -> sapien.Pose:
    """`pose` moved by the world-frame `offset`, its orientation kept (a straight grasp path)."""
    return sapien.Pose(p=(np.asarray(pose.p) + offset).tolist(), q=pose.q)


def approach_pose(point, approach, finger_axis) -> sapien.Pose:
    """A TCP pose at `point` whose z (approach) is `approach` and whose y (finger travel) is
    `finger_axis` made orthogonal to it."""
    z = np.asarray(approach, dtype=np.float64)
    z = z / np.linalg.norm(z)
    y = np.asarray(finger_axis, dtype=np.float64)
    y = y - (y @ z) * z
    if np.linalg.norm(y) < 1e-6:
        y = np.cross(z, [1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.cross(z, [0.0, 1.0, 0.0])
    y = y / np.linalg.norm(y)
    x = np.cross(y, z)
    return sapien.Pose(p=np.asarray(point, dtype=np.float64).tolist(),
                       q=mat_to_quat(np.stack([x, y, z], axis=1)).tolist())
