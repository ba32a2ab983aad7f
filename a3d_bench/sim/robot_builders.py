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

    def __init__(self, cache: dict):
        super().__init__()
        self._cache = cache

    def _key(self, urdf_file, srdf_file, package_dir) -> tuple:
        def material(m):  # a PhysxMaterial, or the loader's (static, dynamic, restitution) values
            if isinstance(m, sapien.physx.PhysxMaterial):
                return (m.static_friction, m.dynamic_friction, m.restitution)
            return tuple(m) if isinstance(m, (list, tuple)) else m

        def per_link(d, value=lambda v: v):
            return tuple(sorted((k, value(v)) for k, v in d.items()))

        return (str(urdf_file), srdf_file, package_dir, self.name, self.fix_root_link, self.scale,
                self.load_multiple_collisions_from_file, self.multiple_collisions_decomposition,
                repr(self.multiple_collisions_decomposition_params), self.collision_is_visual,
                self.revolute_unwrapped, self.disable_self_collisions, material(self._material),
                self._patch_radius, self._min_patch_radius, self._density,
                per_link(self._link_material, material), per_link(self._link_patch_radius),
                per_link(self._link_min_patch_radius), per_link(self._link_density))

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
