"""`A3D-PartDrop-v1`: catalog parts dropped onto the work table on a grid (asset checks, contact sheet).

Each part sits in its catalog frame in its own grid cell, far enough from its neighbours
that they never touch; one camera per part looks at its cell.
"""
from __future__ import annotations

import math

import numpy as np
import sapien
import torch
from mani_skill.sensors.camera import CameraConfig
from mani_skill.utils import sapien_utils
from mani_skill.utils.registration import register_env
from mani_skill.utils.structs.types import SimConfig

from ..geometry import pose_delta
from ..parts.catalog import Catalog
from ..sim import support_gripper  # noqa: F401  (registers the agent)
from ..sim.builders import build_part, build_table
from ..sim.unscored_env import UnscoredEnv


ENV_ID = "A3D-PartDrop-v1"


@register_env(ENV_ID, max_episode_steps=200)
class PartDropEnv(UnscoredEnv):
    env_id = ENV_ID
    SUPPORTED_ROBOTS = ["a3d_support_gripper"]

    def __init__(self, *args, part_ids: list[str], catalog: Catalog | None = None, drop_height: float = 0.01,
                 spacing: float = 1.5, camera_size: int = 160, table_margin: float = 0.5, **kwargs):
        self.catalog = catalog or Catalog.load()
        self.part_specs = [self.catalog.part(p) for p in part_ids]
        self.drop_height = drop_height
        self.spacing = spacing
        self.cols = max(1, math.ceil(math.sqrt(len(part_ids))))
        self.camera_size = camera_size
        self.table_margin = table_margin  # beyond the grid; the contact sheet widens it to fill every view
        super().__init__(*args, robot_uids="a3d_support_gripper", **kwargs)

    def cell(self, i: int) -> np.ndarray:
        return np.array([(i % self.cols) * self.spacing, (i // self.cols) * self.spacing, 0.0])

    @property
    def _default_sim_config(self):
        return SimConfig(sim_freq=200, control_freq=20)

    @property
    def _default_sensor_configs(self):
        cams = []
        for i, spec in enumerate(self.part_specs):
            lo, hi = spec.bounds()
            c = (lo + hi) / 2 + self.cell(i)
            r = float(np.linalg.norm(hi - lo)) * 1.1 + 0.08
            eye = c + r * np.array([0.7, -0.8, 0.65])
            cams.append(CameraConfig(f"view{i}", sapien_utils.look_at(eye.tolist(), c.tolist()),
                                     self.camera_size, self.camera_size, 0.8, 0.01, 10))
        return cams

    def _load_agent(self, options: dict):
        # ManiSkill 3.0.1 needs an agent; the support gripper is parked far above the scene
        super()._load_agent(options, sapien.Pose(p=[0, 0, 5]))

    def _load_scene(self, options: dict):
        rows = math.ceil(len(self.part_specs) / self.cols)
        half = (self.cols * self.spacing / 2 + self.table_margin, rows * self.spacing / 2 + self.table_margin)
        build_table(self.scene, center=((self.cols - 1) * self.spacing / 2, (rows - 1) * self.spacing / 2),
                    half_xy=half)
        self.parts = [build_part(self.scene, self.catalog, s.id, f"part{i}", self._start_pose(i))
                      for i, s in enumerate(self.part_specs)]

    def _start_pose(self, i: int) -> sapien.Pose:
        return sapien.Pose(p=(self.cell(i) + [0, 0, self.drop_height]).tolist())

    def _initialize_episode(self, env_idx: torch.Tensor, options: dict):
        for i, part in enumerate(self.parts):
            part.set_pose(self._start_pose(i))
            part.set_linear_velocity(torch.zeros(3))
            part.set_angular_velocity(torch.zeros(3))

    def render_alone(self, i: int) -> np.ndarray:
        """RGB (size, size, 3) uint8 of camera `view{i}` with every other part hidden."""
        for j, part in enumerate(self.parts):
            for obj in part._objs:
                body = obj.find_component_by_type(sapien.render.RenderBodyComponent)
                if body is not None:
                    body.visibility = 1.0 if j == i else 0.0
        self.scene.update_render(update_sensors=True, update_human_render_cameras=False)
        cam = self._sensors[f"view{i}"]
        cam.capture()
        return cam.get_obs(rgb=True, depth=False, position=False, segmentation=False)["rgb"][0].numpy().astype(np.uint8)

    def part_poses(self) -> np.ndarray:
        return np.stack([p.pose.raw_pose[0].numpy() for p in self.parts])


def settle(part_ids: list[str], catalog: Catalog | None = None, settle_s: float = 2.0, measure_s: float = 1.0,
           drop_height: float = 0.01) -> dict[str, tuple[float, float]]:
    """Drop parts, let them settle for settle_s, return each part's (translation m, rotation deg)
    change over the following measure_s of simulated time."""
    import gymnasium as gym

    env = gym.make(ENV_ID, part_ids=list(part_ids), catalog=catalog, drop_height=drop_height,
                   obs_mode="none", render_mode=None, sim_backend="physx_cpu", render_backend="none")
    try:
        env.reset(seed=0)
        u = env.unwrapped
        for _ in range(int(round(settle_s * u.sim_freq))):
            u.scene.step()
        p0 = u.part_poses()
        for _ in range(int(round(measure_s * u.sim_freq))):
            u.scene.step()
        p1 = u.part_poses()
    finally:
        env.close()
    return {pid: pose_delta(a, b) for pid, a, b in zip(part_ids, p0, p1)}
