"""The shared dual-arm support scene and the attempt protocol, common to the four tasks.

Scene: the work table (top at z = 0), a Panda tool arm mounted facing the operation and kept on
its grasp by IK (sim/tool_arm.py), the floating Panda support gripper (root PD stiffness from the
config) and one assembly of the chosen split. The scene is rebuilt at every reset (the seed picks
the assembly, then its random pose): PhysX carries solver state from one episode into the next
inside a reused scene (measured, docs/design.md), and only a fresh PhysX scene makes an episode
bit-identical given its seed whatever ran before it. The rebuild is kept cheap: no full garbage
collection per reset, robot visuals decimated once per env (sim/visual_lod.py). One `step(action)` is one support attempt:

  1. validate u = (p_sp, R); place the gripper `support_clearance` off p_sp along d
     (steps 1-2: tasks/support_execution.py);
     reject a start pose in collision;
  2. approach along -d until the contact force reaches `support_preload`, then hold
     there with the stiff root PD (the support model: a stiff, blocking hand with a small preload);
  3. run the operation (task-specific: the operated part is driven as if held by the tool;
     the base is a free body moved only by physics) while tracking the base's motion;
     stop early when it passes `max_translation` / `max_rotation` (tasks/operation.py);
  4. back off (the support gripper retracts, the tool returns the part to its start: every
     attempt performs the whole operation), measure m = the base's relative SE(3) over the
     attempt, compute goal completion and the reward (tasks/attempt.py), take a new observation.

Cameras render only in `observe()` (4 cameras, once per attempt), never during physics steps.
"""
from __future__ import annotations

import gc
from dataclasses import dataclass

import numpy as np
import sapien
import torch
from gymnasium.utils import seeding
from mani_skill.sensors.camera import CameraConfig
from mani_skill.utils import sapien_utils
from mani_skill.utils.structs.types import SimConfig

from ..geometry import pose_to_mat, quat_to_mat
from ..parts.catalog import SPLIT_NAMES, Catalog
from ..parts.spec import AssemblySpec, CatalogError
from ..sim.builders import actor_pose, build_part, build_table
from ..sim.robot_builders import install_cached_urdf_loader
from ..sim.unscored_env import UnscoredEnv
from ..sim.hands import SPRING_HAND, HandSpec
from ..sim.support_gripper import support_gripper_class
from ..sim.visual_lod import simplify_visuals
from ..sim.tool_arm import ARM_BIT, WORLD_BIT, ToolArm, set_collision_bits
from .attempt import AttemptResult, score_attempt
from .config import TaskConfig
from .hidden_physics import HiddenDynamics
from .observation import Observation, PartNotVisible, fuse_camera_points
from .operation import OperationRun
from .spaces import action_space, observation_space
from .support import InvalidAction, validate_action
from .support_execution import GRIPPER_PARK, SupportGripperExecution
from .tool_mount import ToolArmMount

HOLD_POSE = sapien.Pose(p=[0.0, 0.0, 0.0])  # build pose; the episode pose is set at initialisation
TOOL_BASE = sapien.Pose(p=[-1.1, 0.0, 0.0])  # load pose only: every episode mounts the arm at its operation


@dataclass
class Assembly:
    """One assembly's actors and coupling joint inside the scene."""

    spec: AssemblySpec
    base: object
    operated: object | None
    joint: object | None       # PhysxDriveComponent base <-> operated


def _unbatched_action(action):
    """A ManiSkill-style batched action ((1, 12) numpy or torch, from a vector env or a wrapper)
    as the one scene's 12-vector; anything else as given."""
    if isinstance(action, torch.Tensor):
        action = action.detach().cpu().numpy()
    if isinstance(action, np.ndarray) and action.shape == (1, 12):
        return action[0]
    return action


class A3DSupportEnv(HiddenDynamics, SupportGripperExecution, ToolArmMount, OperationRun, UnscoredEnv):
    """Base class of the A3D tasks; subclasses implement the operation hooks."""

    SUPPORTED_ROBOTS = [("panda", "a3d_support_gripper")]
    task_category = ""
    default_config = TaskConfig()
    default_op_speed = 1.0
    support_hand: HandSpec = SPRING_HAND  # what the support's fingers do when they close (sim/hands.py)
    # render the observation after an episode's last attempt (Gymnasium's step always returns one;
    # the protocol's runner, which never reads it, turns this off: eval/protocol.py)
    observe_final = True

    def __init__(self, *args, split: str = "train", config: TaskConfig | None = None,
                 catalog: Catalog | None = None, assemblies: list[str] | None = None,
                 support_hand: HandSpec | None = None, **kwargs):
        self.cfg = config or self.default_config
        if not isinstance(self.cfg, TaskConfig):
            raise TypeError(f"config must be a TaskConfig, got {type(self.cfg).__name__}")
        self._check_hidden_config()
        self.catalog = catalog or Catalog.load()
        self.split = split
        specs = self.catalog.split_assemblies(self.task_category, split)
        if not specs:
            raise CatalogError(f"catalog {self.catalog.catalog_version} has no {self.task_category} furniture in its "
                               f"{split} tier (tiers with furniture: "
                               f"{', '.join(t for t in SPLIT_NAMES if self.catalog.splits[self.task_category].get(t))})")
        if assemblies is not None:
            by_id = {a.id: a for a in specs}
            unknown = [a for a in assemblies if a not in by_id]
            if unknown:
                raise CatalogError(f"assembly {unknown[0]!r} is not in the {self.task_category}/{split} split; "
                                   f"valid: {', '.join(sorted(by_id))}")
            specs = [by_id[a] for a in assemblies]
        self.specs = specs
        self.op_speed = self.cfg.op_speed or self.default_op_speed
        self._rng = np.random.default_rng(0)
        self.active: Assembly | None = None
        self.attempt_index = 0
        self.progress = 0.0
        if support_hand is not None:  # another hand than the task's (probes of benchmark 1.0's hand only:
            self.support_hand = support_hand  # the runners never pass it, so no cell is made with it)
        support = support_gripper_class(self.cfg.support_stiffness, self.cfg.support_damping,
                                        self.cfg.support_force_limit, self.support_hand)
        # a fresh scene at every reset: the only way to make an episode independent of the
        # episodes before it (a reused PhysX scene carries solver state across episodes)
        kwargs.setdefault("reconfiguration_freq", 1)
        self._visual_cache: dict = {}  # decimated robot meshes and the arm's kinematic model, once per env
        self._robot_builders: dict = {}  # the robots' parsed URDF builders, once per env (sim/robot_builders.py)
        kwargs.setdefault("obs_mode", "none")
        kwargs.setdefault("sim_backend", "physx_cpu")
        self.SUPPORTED_ROBOTS = [("panda", support)]  # this instance's support-gripper class
        self._constructed = False  # BaseEnv.__init__ calls reset() and wants its own obs format
        n_parts = 1 if self.task_category == "pickup" else 2
        self._observation_space = observation_space(n_parts, self.cfg.points_per_part)
        super().__init__(*args, robot_uids=("panda", support), **kwargs)
        self._constructed = True
        self.action_space = self.single_action_space = action_space()

    @property
    def observation_space(self):
        """The Gymnasium space of what reset() and step() return (an `Observation` dict)."""
        return self._observation_space

    @property
    def single_observation_space(self):
        return self._observation_space

    # ------------------------------------------------------------------ scene
    @property
    def _default_sim_config(self):
        return SimConfig(sim_freq=self.cfg.sim_freq, control_freq=self.cfg.control_freq)

    @property
    def _default_sensor_configs(self):
        cams = []
        target = [0.0, 0.0, 0.08]
        for name, (x, y) in {"front": (0.8, 0), "back": (-0.8, 0), "left": (0, 0.8), "right": (0, -0.8)}.items():
            pose = sapien_utils.look_at([x, y, 0.67], target)
            # 50 deg vertical field of view frames the ~0.8 m work area from ~1 m away
            cams.append(CameraConfig(name, pose, self.cfg.camera_width, self.cfg.camera_height, np.deg2rad(50.0),
                                     0.05, 3.0, shader_pack="default"))
        return cams

    @property
    def _default_human_render_camera_configs(self):
        return CameraConfig("render", sapien_utils.look_at([1.0, -1.0, 0.9], [0, 0, 0.1]), 512, 512, 1.0, 0.01, 10)

    def _clear(self):
        """ManiSkill's `_clear` with a cheap garbage collection. ManiSkill ends it with a full
        `gc.collect()` (~0.11 s of every reset here: it walks every object of torch and ManiSkill);
        skipping it leaks the old scene's reference cycles (2.3 GB after 300 resets, measured). So
        the first clear collects once and freezes what is alive (`gc.freeze()`: imports, catalog,
        this env), and every later clear collects only what was made since: 2-3 ms, memory flat
        (docs/design.md)."""
        self._close_viewer()
        self.agent = None
        self._sensors = dict()
        self._human_render_cameras = dict()
        self.scene = None
        self._hidden_objects = []
        gc.collect()
        if not getattr(self, "_gc_frozen", False):
            gc.freeze()
            self._gc_frozen = True

    def close(self):
        super()._clear()  # the full clean-up, garbage collection included

    def _load_agent(self, options: dict):
        # the robots' URDF/SRDF are parsed once per env; every rebuilt scene reuses the builders
        install_cached_urdf_loader(self.scene, self._robot_builders)
        super()._load_agent(options, [TOOL_BASE, GRIPPER_PARK])

    def _load_scene(self, options: dict):
        """Build the table and this episode's assembly (chosen by the episode seed or options)."""
        build_table(self.scene)
        options = options or {}
        if options.get("assembly") is not None:
            ids = [a.id for a in self.specs]
            if options["assembly"] not in ids:
                raise CatalogError(f"assembly {options['assembly']!r} not in this env's split; valid: {', '.join(ids)}")
            spec = self.specs[ids.index(options["assembly"])]
        else:
            spec = self.specs[int(self._rng.integers(len(self.specs)))]
        self._draw_hidden()
        base = build_part(self.scene, self.catalog, spec.base_part, "base", HOLD_POSE)
        operated = None
        if spec.operated_part is not None:
            operated = build_part(self.scene, self.catalog, spec.operated_part, "operated",
                                  HOLD_POSE * sapien.Pose(p=list(spec.operated_pos)), kinematic=True)
        self.active = Assembly(spec, base, operated, None)
        self._load_task_objects()

    def _load_task_objects(self):
        """Hook for task-specific actors (e.g. the pick-up tool anchor)."""

    def _after_reconfigure(self, options):
        super()._after_reconfigure(options)
        self.active.joint = self._make_coupling(self.active)
        self._record_nominal_physics()
        self.tool = self.agent.agents[0]
        self.support = self.agent.agents[1]
        self.tool.robot.set_qpos(self.tool.keyframes["rest"].qpos)
        self.tool_mounted = False
        self.tool_arm = ToolArm(self.tool, self.cfg.tool_arm_collisions, self._visual_cache.get("pinocchio"))
        self._visual_cache["pinocchio"] = self.tool_arm._pin
        if self.cfg.tool_arm_collisions:  # the support collides with the world and the arm
            set_collision_bits(self.support.robot.get_links(), WORLD_BIT | ARM_BIT, WORLD_BIT | ARM_BIT)
        if self.cfg.robot_mesh_detail < 1.0:
            for agent in (self.tool, self.support):
                simplify_visuals(agent.robot.get_links(), self.cfg.robot_mesh_detail, self._visual_cache)
        self._root_joints = [j for j in self.support.robot.get_active_joints() if j.name.startswith("root")]
        self._finger_joints = [j for j in self.support.robot.get_active_joints() if "finger" in j.name]
        self._gripper_px_joints = [j._objs[0] for j in self._root_joints + self._finger_joints]
        self._gripper_bodies = {link._objs[0] for link in self.support.robot.get_links()}

    def _make_coupling(self, a: Assembly):
        """Create the task's joint for assembly `a` (subclasses)."""
        return None

    # ------------------------------------------------------------------ episodes
    def reset(self, seed=None, options=None):
        if isinstance(seed, (list, tuple)):  # ManiSkill passes a list (one per parallel env)
            seed = seed[0]
        if seed is None:  # as Gymnasium: continue the generator of the last seeded reset, if any
            gen = getattr(self, "_np_random", None)
            seed = int(gen.integers(2**31)) if gen is not None else int(np.random.SeedSequence().entropy % (2**31))
        self._a3d_seed = int(seed)
        self._rng = np.random.default_rng(self._a3d_seed)
        self._np_random, _ = seeding.np_random(self._a3d_seed)  # Gymnasium's env.np_random, as gym.Env.reset sets it
        out = super().reset(seed=seed, options=options)
        if not self._constructed:
            return out
        info = self._info()
        info["reconfigure"] = out[1]["reconfigure"]  # ManiSkill's key (RecordEpisode reads it)
        return out[0], info  # BaseEnv.reset's get_obs: this env's observe()

    def get_obs(self, info: dict | None = None, unflattened: bool = False):
        """ManiSkill's observation hook (BaseEnv.reset and its tools, e.g. trajectory replay, call
        it): the A3D `Observation` of the current scene once the env is built."""
        if not getattr(self, "_constructed", False):
            return super().get_obs(info, unflattened)
        return self.observe()

    def _initialize_episode(self, env_idx: torch.Tensor, options: dict):
        self._cached_obs = None
        lo, hi = self.catalog.part(self.active.spec.base_part).bounds()
        centre = (lo + hi) / 2
        yaw = np.deg2rad(self._rng.uniform(-self.cfg.yaw_range, self.cfg.yaw_range))
        xy = self._rng.uniform(-self.cfg.pos_noise, self.cfg.pos_noise, 2)
        q = [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
        rot = quat_to_mat(q)
        origin = np.r_[xy, 0.0] - rot @ np.r_[centre[:2], 0.0]
        self.base_start = sapien.Pose(p=origin.tolist(), q=q)
        self._place(self.active, self.base_start)
        self._park_gripper()
        self.attempt_index = 0
        self.progress = 0.0
        self.episode_done = False
        self._init_operation()
        self._mount_tool_arm()
        for _ in range(int(0.2 * self.cfg.sim_freq)):  # let contacts settle
            self.scene.step()
        # the hidden draw acts from here on: the parts settled with nominal physics, so nothing of
        # the draw shows in the first observation (a heavier base would sink a micrometre deeper)
        self.set_hidden(self.hidden)

    def _place(self, a: Assembly, base_pose: sapien.Pose):
        a.base.set_pose(base_pose)
        a.base.set_linear_velocity(torch.zeros(3))
        a.base.set_angular_velocity(torch.zeros(3))
        if a.operated is not None:
            a.operated.set_pose(base_pose * sapien.Pose(p=list(a.spec.operated_pos)))

    # ------------------------------------------------------------------ observation
    def observe(self) -> Observation:
        """Render the 4 cameras once and fuse them into the per-part point cloud."""
        self._sync_tool_arm()
        self.scene.update_render()
        frames = []
        for cam in self._sensors.values():
            cam.capture()
            # raw SAPIEN textures as numpy (ManiSkill's get_picture converts each to a torch tensor
            # first, ~4 ms a texture): float positions (m, camera GL frame), not int16 millimetres
            rc = cam.camera._render_cameras[0]
            pos, normal, seg = (rc.get_picture(name) for name in ("Position", "Normal", "Segmentation"))
            frames.append({"position": pos[..., :3], "normal": normal[..., :3],
                           "segmentation": seg[..., 1],  # actor/link level id
                           "cam2world": cam.camera.get_model_matrix()[0].numpy()})
        parts = [self.active.base] + ([self.active.operated] if self.active.operated is not None else [])
        ids = [int(p.per_scene_id[0]) for p in parts]
        seed = self._a3d_seed * 31 + self.attempt_index
        points = fuse_camera_points(frames, ids, self.cfg.points_per_part, seed)
        names = tuple(s for s in (self.active.spec.base_part, self.active.spec.operated_part) if s)
        self._cached_obs = ((self._a3d_seed, self.attempt_index), points[0])
        g = self.tool_grasp()
        return Observation(points, self.operation_point(), self.tool_state(), np.r_[g.p, g.q], names,
                           self.task_category, self.tool_arm_chain())

    def render(self):
        """ManiSkill's render. Mid-attempt (a RecordEpisode frame) the non-colliding tool arm is posed
        on the held part for the picture only: its IK warm start and miss count are put back, so a
        filmed episode runs exactly as an unfilmed one (the next observation solves from the same
        joints)."""
        arm = self.tool_arm
        if arm is None or not getattr(self, "_tool_arm_stale", False):
            self._sync_tool_arm()
            return super().render()
        saved = (arm._q.copy(), arm.ik_failures)
        self._sync_tool_arm()
        try:
            return super().render()
        finally:
            arm._q, arm.ik_failures = saved
            self._tool_arm_stale = True

    def tool_state(self) -> np.ndarray:
        body = self.active.operated if self.active.operated is not None else self.active.base
        return actor_pose(body)

    def base_pose(self) -> np.ndarray:
        return actor_pose(self.active.base)

    def world_from_base(self, local) -> np.ndarray:
        T = pose_to_mat(self.base_pose())
        return T[:3, :3] @ np.asarray(local, dtype=np.float64) + T[:3, 3]

    def operation_point(self) -> np.ndarray:
        """p_op in the world: the coupling anchor (screw: top of the part; rail: handle; lift: grasp)."""
        return self.world_from_base(self.active.spec.coupling.anchor)

    def operation_direction(self) -> np.ndarray:
        raise NotImplementedError

    def snapshot(self) -> dict:
        """Everything needed to re-run an attempt from here (the oracle's what-if)."""
        return {"sim": self.get_state_dict(), "progress": self.progress, "attempt": self.attempt_index,
                "done": self.episode_done, "cache": getattr(self, "_cached_obs", None), "task": self._task_state(),
                "hidden": dict(self.hidden)}

    def restore(self, snap: dict) -> None:
        self.set_state_dict(snap["sim"])
        self.progress, self.attempt_index, self.episode_done = snap["progress"], snap["attempt"], snap["done"]
        self._cached_obs = snap["cache"]
        self._restore_task_state(snap["task"])
        self.set_hidden(snap["hidden"])

    def _task_state(self):
        return None

    def _restore_task_state(self, state) -> None:
        pass

    # ------------------------------------------------------------------ the attempt
    def step(self, action):
        """One support attempt. Returns ManiSkill's batched form for its one scene: obs (the
        `Observation`, unbatched: docs/design.md), reward, terminated, truncated as (1,) torch
        tensors, and `info` with ManiSkill's `success`, `fail`, `elapsed_steps` ((1,) tensors)
        beside the attempt's `result`. `action`: a SupportAction, a 12-vector (numpy, torch, or
        batched (1, 12)), None (no support) or an InvalidAction."""
        if self.active is None:
            raise RuntimeError("call reset() before step()")
        if self.episode_done:
            raise RuntimeError("episode finished (success or attempts exhausted): call reset()")
        result = self.run_attempt(_unbatched_action(action))
        self.attempt_index += 1
        self._elapsed_steps += 1
        self.progress = 0.0
        self._init_operation()  # the tool has returned the part: the next observation shows the start
        self._grasp_with_tool()
        self.episode_done = result.success or self.attempt_index >= self.cfg.max_attempts
        info = self._info(result)
        obs = None
        if self.episode_done and not self.observe_final:
            info["observation_skipped"] = True  # nothing reads it: 4 renders and a fusion saved
        else:
            try:
                obs = self.observe()
            except PartNotVisible as e:  # the attempt threw a part out of every camera: the episode ends
                # with an all-zero cloud (still an element of the observation space)
                self.episode_done = True
                info["observation_error"] = str(e)
                g = self.tool_grasp()
                obs = Observation(np.zeros(self._observation_space["points"].shape, np.float32),
                                  self.operation_point(), self.tool_state(), np.r_[g.p, g.q], (), self.task_category)
        done = torch.tensor([self.episode_done])
        info.update(success=torch.tensor([bool(result.success)]), fail=done & ~torch.tensor([bool(result.success)]),
                    elapsed_steps=self._elapsed_steps.clone())
        return obs, torch.tensor([result.reward], dtype=torch.float32), done, torch.tensor([False]), info

    def _control_step_done(self) -> None:
        """Called once per control step of an attempt's approach and operation: ManiSkill's
        `_after_simulation_step` hook, so that RecordEpisode(render_substeps=True) records the
        attempt at the control rate (a no-op otherwise)."""
        self._after_simulation_step()

    def _info(self, result: AttemptResult | None = None) -> dict:
        # never the hidden state nor the operation's direction: an agent or wrapper reading `info`
        # could cheat with them; labels and the oracle read env.privileged() (docs/protocol.md)
        return {"assembly": self.active.spec.id, "furniture_type": self.active.spec.furniture_type,
                "attempt": self.attempt_index, "seed": self._a3d_seed, "result": result,
                "base_pose": self.base_pose(), "tool_mounted": self.tool_mounted,
                "tool_ik_failures": self.tool_arm.ik_failures}

    def run_attempt(self, action) -> AttemptResult:
        """One attempt. `action`: a SupportAction or 12-vector; None = no support (the sanity floor);
        an InvalidAction instance records a failed attempt with its reason (e.g. a method that crashed)."""
        # every attempt performs the whole operation: the tool has returned the part to its start
        self.progress = 0.0
        self._hold_s = None  # set by the support's approach; None = no support this attempt
        self._init_operation()
        self._grasp_with_tool()
        start = self.base_pose()
        if isinstance(action, InvalidAction):
            return self._score(AttemptResult(False, action.reason), start)
        if action is None:
            res = AttemptResult(True, "ok", contact_with="none")
        else:
            try:
                act = validate_action(action, self._last_base_cloud(), self.cfg.point_tolerance)
                force, touched = self._execute_support(act)
            except InvalidAction as e:
                self._park_gripper()
                return self._score(AttemptResult(False, e.reason), start)
            res = AttemptResult(True, "ok", contact_force=force, contact_with=touched)
        self._run_operation(res, start)
        self._back_off()
        self._park_gripper()
        for _ in range(int(0.1 * self.cfg.sim_freq)):
            self.scene.step()
        return self._score(res, start)

    def _last_base_cloud(self) -> np.ndarray:
        obs = getattr(self, "_cached_obs", None)
        if obs is None or obs[0] != (self._a3d_seed, self.attempt_index):
            self._cached_obs = ((self._a3d_seed, self.attempt_index), self.observe().base_points)
        return self._cached_obs[1]

    def _score(self, res: AttemptResult, start: np.ndarray) -> AttemptResult:
        return score_attempt(res, start, self._scored_end_pose(), self.progress / self.goal_amount(), self.cfg)

    def _scored_end_pose(self) -> np.ndarray:
        """The base pose an attempt's motion m is measured to (pick-up: at the end of the lift)."""
        return self.base_pose()
