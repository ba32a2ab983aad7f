"""The robots' articulation builders, parsed from their URDF/SRDF once per env and reused by every rebuilt scene.

The scene is rebuilt at every reset (tasks/base_env.py), and ManiSkill's agent loader parses the
robot's URDF and SRDF again each time (XML -> urchin tree -> link, joint, collision and visual
records: ~4 ms for the two Pandas per reset, measured with `benchmarks/trials.py`'s profile). The
parse depends only on the files and the loader's settings, never on the scene; a builder holds
its scene in one attribute, set by `set_scene`. So a loader of this module keeps each parse's
builders in a dict owned by the env and hands the same builders, pointed at the new scene, to
the next build. Building from a builder does not change it except for the scene indices it fills
in on its first build (the same value for a single-scene env), so every build makes the same
articulation: the episodes are bit-identical to parsing afresh (tests/sim/test_robot_builders.py).
"""
from __future__ import annotations

import sapien
from mani_skill.utils.building.urdf_loader import URDFLoader


class CachedURDFLoader(URDFLoader):
    """ManiSkill's URDF loader whose `parse` result is kept in `cache` (a dict its owner keeps
    across scenes), keyed by the files and every loader setting that shapes the builders."""

    # Every setting of the loader, by attribute name (tests/sim/test_robot_builders.py checks that a
    # fresh ManiSkill loader has no setting outside this list, so a later SAPIEN setting is not missed).
    KEYED_SETTINGS = ("name", "fix_root_link", "scale", "load_multiple_collisions_from_file",
                      "multiple_collisions_decomposition", "multiple_collisions_decomposition_params",
                      "collision_is_visual", "revolute_unwrapped", "disable_self_collisions", "_material",
                      "_patch_radius", "_min_patch_radius", "_density", "_link_material", "_link_patch_radius",
                      "_link_min_patch_radius", "_link_density")

    def __init__(self, cache: dict):
        super().__init__()
        self._cache = cache

    @staticmethod
    def _setting_key(value):
        if isinstance(value, sapien.physx.PhysxMaterial):
            return (value.static_friction, value.dynamic_friction, value.restitution)
        if isinstance(value, dict):  # per-link settings
            return tuple(sorted((k, CachedURDFLoader._setting_key(v)) for k, v in value.items()))
        if isinstance(value, list):
            return tuple(CachedURDFLoader._setting_key(v) for v in value)
        if value is None or isinstance(value, (bool, int, float, str, tuple)):
            return value
        return repr(value)

    def _key(self, urdf_file, srdf_file, package_dir) -> tuple:
        return (str(urdf_file), srdf_file, package_dir,
                *(self._setting_key(getattr(self, name)) for name in self.KEYED_SETTINGS))

    def parse(self, urdf_file, srdf_file=None, package_dir=None):
        key = self._key(urdf_file, srdf_file, package_dir)
        parsed = self._cache.get(key)
        if parsed is None:
            parsed = super().parse(urdf_file, srdf_file, package_dir)
            self._cache[key] = parsed
        for builder in (*parsed["articulation_builders"], *parsed["actor_builders"]):
            builder.set_scene(self.scene)
        return parsed


def install_cached_urdf_loader(scene, cache: dict) -> None:
    """Make `scene.create_urdf_loader()` (what ManiSkill's agents call to load their robot) return a
    `CachedURDFLoader` over `cache`, for this scene object only."""
    def create_urdf_loader():
        loader = CachedURDFLoader(cache)
        loader.set_scene(scene)
        return loader

    scene.create_urdf_loader = create_urdf_loader
