"""The four RGB views the LLM sees, with what turns an answered pixel into a support point.

The views come from cameras at the env's own camera poses and field of view (tasks/base_env.py:
front, back, left, right) at a resolution a vision model can read (default 640x360), created in
the episode's scene next to the env's 128x128 observation cameras. Each view keeps its world
position map and its segmentation, so a pixel maps to the 3-D point it shows and to the part it
belongs to.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .prompt import VIEW_ORDER


@dataclass(frozen=True)
class View:
    name: str
    rgb: np.ndarray        # (H, W, 3) uint8
    position: np.ndarray   # (H, W, 3) float32 world frame; NaN where nothing was hit
    segmentation: np.ndarray  # (H, W) int actor-level id


class ViewCameras:
    """Cameras for one scene: rebuilt when the env rebuilt its scene (every reset)."""

    def __init__(self, width: int = 640, height: int = 360):
        if not (64 <= width <= 1920 and 64 <= height <= 1080):
            raise ValueError(f"LLM view resolution {width}x{height} outside 64x64..1920x1080")
        self.width, self.height = width, height
        self._scene = None
        self._cams: dict = {}  # name -> sapien.render.RenderCameraComponent

    def _build(self, env) -> None:
        import sapien  # here, not at import: the views exist only beside a live scene
        from mani_skill.render.shaders import PREBUILT_SHADER_CONFIGS, set_shader_pack

        set_shader_pack(PREBUILT_SHADER_CONFIGS["default"])  # as ManiSkill does before each of its cameras
        scene = env.scene.sub_scenes[0]
        self._cams = {}
        for name in VIEW_ORDER:
            cfg = env._sensor_configs[name]
            cam = sapien.render.RenderCameraComponent(self.width, self.height)
            cam.set_fovy(float(cfg.fov), compute_x=True)
            cam.near, cam.far = float(cfg.near), float(cfg.far)
            entity = sapien.Entity()
            entity.name = f"llm-view-{name}"
            entity.add_component(cam)
            entity.set_pose(cfg.pose.sp)
            scene.add_entity(entity)
            self._cams[name] = cam
        self._scene = env.scene

    def render(self, env) -> list[View]:
        if self._scene is not env.scene:
            self._build(env)
        env._sync_tool_arm()
        env.scene.update_render()
        views = []
        for name in VIEW_ORDER:
            cam = self._cams[name]
            cam.take_picture()
            rgb = (np.clip(cam.get_picture("Color")[..., :3], 0, 1) * 255).astype(np.uint8)
            pos = cam.get_picture("Position")
            seg = cam.get_picture("Segmentation")[..., 1].astype(np.int64)
            T = cam.get_model_matrix()
            world = (pos[..., :3] @ T[:3, :3].T + T[:3, 3]).astype(np.float32)
            world[pos[..., 2] >= 0] = np.nan  # no surface within the far plane
            views.append(View(name, rgb, world, seg))
        return views


def pixel_to_point(view: View, row: int, col: int, base_points: np.ndarray, tolerance: float):
    """The base-part point shown at (row, col): the pixel's 3-D point snapped to the nearest point
    of the base's observed cloud, or None when the pixel shows no surface or a surface farther than
    `tolerance` (m) from the base (off the object). Returns (index into base_points, distance)."""
    p = view.position[row, col]
    if not np.all(np.isfinite(p)):
        return None, float("inf")
    d = np.linalg.norm(base_points[:, :3] - p, axis=1)
    i = int(np.argmin(d))
    if d[i] > tolerance:
        return None, float(d[i])
    return i, float(d[i])
