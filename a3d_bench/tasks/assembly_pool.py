"""Every assembly of an env's split, built once into the scene; one is active per episode.

A mixin of `A3DSupportEnv`. Rebuilding the ManiSkill scene at every reset (benchmark v0.2) cost
~0.2 s per episode, half of it a `gc.collect()` inside ManiSkill's `_clear`, more than the
physics of a whole trial. Instead the scene is built once: the table, both arms, the cameras and
every assembly of the split. The assemblies that are not in use are parked: kinematic, far beyond
every camera's far plane and apart from each other, so they touch nothing and show in no image.
At reset the episode's assembly (drawn from the episode seed, as before) is moved onto the table
and made dynamic; the one before it goes back to its parking place.

Bit-identity: an episode depends only on its seed, not on what ran before it in the process (the
scene holds the same bodies in the same order at every reset, poses, velocities, joint positions
and drive targets are all set explicitly, and the active base's contact pairs are created fresh
because it arrives from beyond the broad phase of everything else). Tested by running episodes
in two orders and against a freshly built scene (tests/test_scene_reuse.py).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sapien

from ..parts.spec import CatalogError
from ..sim.builders import build_part, rigid_component

PARK_ORIGIN = (40.0, 40.0, 10.0)  # m: beyond every camera's 3 m far plane
PARK_SPACING = 3.0                # m between parked assemblies (no two touch)


@dataclass
class Assembly:
    """One assembly's actors and coupling joint inside the scene."""

    spec: object               # AssemblySpec
    base: object
    operated: object | None
    joint: object | None       # PhysxDriveComponent base <-> operated
    park: sapien.Pose          # where it waits while another assembly is in use


class AssemblyPool:
    """Mixin: build every assembly once, park the unused ones, activate one per episode
    (needs `scene`, `catalog`, `specs`; sets `assemblies` and `active`)."""

    def _build_assemblies(self) -> None:
        self.assemblies: dict[str, Assembly] = {}
        for i, spec in enumerate(self.specs):
            park = sapien.Pose(p=[PARK_ORIGIN[0] + PARK_SPACING * i, PARK_ORIGIN[1], PARK_ORIGIN[2]])
            base = build_part(self.scene, self.catalog, spec.base_part, f"base_{spec.id}", park)
            operated = None
            if spec.operated_part is not None:
                operated = build_part(self.scene, self.catalog, spec.operated_part, f"operated_{spec.id}",
                                      park * sapien.Pose(p=list(spec.operated_pos)), kinematic=True)
            self.assemblies[spec.id] = Assembly(spec, base, operated, None, park)
        self.active = None

    def _couple_assemblies(self) -> None:
        """The task's coupling joint of every assembly (after the scene is set up)."""
        for a in self.assemblies.values():
            a.joint = self._make_coupling(a)
            self._park(a)

    def _park(self, a: Assembly) -> None:
        body = rigid_component(a.base)
        body.disable_gravity = True
        a.base.set_pose(a.park)
        body.set_linear_velocity(np.zeros(3))
        body.set_angular_velocity(np.zeros(3))
        if a.operated is not None:
            a.operated.set_pose(a.park * sapien.Pose(p=list(a.spec.operated_pos)))

    def _activate(self, spec_id: str) -> "Assembly":
        """Make `spec_id` the episode's assembly (dynamic base). The previous one (the same one
        included) is parked first and the scene stepped once, so that PhysX drops every contact
        pair it had (a pair that survives a teleport keeps its contact cache and changes the next
        episode); the step runs at every reset, the first after a build too, so every episode
        starts from the same sequence."""
        a = self.assemblies[spec_id]
        if self.active is not None:
            self._park(self.active)
        self.scene.step()
        body = rigid_component(a.base)
        body.disable_gravity = False
        body.wake_up()
        self.active = a
        return a

    def _pick_assembly(self, options: dict, rng: np.random.Generator) -> str:
        """The episode's assembly id: `options["assembly"]`, else drawn from the episode RNG."""
        ids = [s.id for s in self.specs]
        if options.get("assembly") is not None:
            if options["assembly"] not in ids:
                raise CatalogError(f"assembly {options['assembly']!r} not in this env's split; valid: {', '.join(ids)}")
            return options["assembly"]
        return ids[int(rng.integers(len(ids)))]
