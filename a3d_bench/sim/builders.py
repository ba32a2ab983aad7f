"""Build catalog parts and the work table into a ManiSkill scene.

Collision geometry is the part's primitives (exact); the visual is the catalog's mesh file.
The work table's top surface is the plane z = 0.
"""
from __future__ import annotations

import numpy as np
import sapien

from ..parts.catalog import Catalog
from ..parts.spec import PartSpec

# SAPIEN cylinders lie along x; our primitives are z-aligned: rotate x onto z.
_X_TO_Z = sapien.Pose(q=[np.cos(-np.pi / 4), 0, np.sin(-np.pi / 4), 0])
TABLE_HALF = (0.8, 0.8, 0.05)
TABLE_FRICTION = 0.3


def part_builder(scene, catalog: Catalog, part: PartSpec, friction_scale: float = 1.0):
    """An ActorBuilder with the part's collision shapes, density, friction and visual mesh."""
    b = scene.create_actor_builder()
    mu = part.friction * friction_scale
    mat = sapien.physx.PhysxMaterial(static_friction=mu, dynamic_friction=mu, restitution=0.0)
    for i, p in enumerate(part.primitives):
        pose = sapien.Pose(p=list(p.pos))
        if p.kind == "box":
            b.add_box_collision(pose, half_size=p.size, material=mat, density=part.density)
        elif p.kind == "cylinder":
            b.add_cylinder_collision(pose * _X_TO_Z, radius=p.size[0], half_length=p.size[1], material=mat,
                                     density=part.density)
        elif p.kind == "sphere":
            b.add_sphere_collision(pose, radius=p.size[0], material=mat, density=part.density)
        else:  # the prism's hull file already carries its position
            b.add_convex_collision_from_file(str(catalog.collision_path(part.id, i)), material=mat,
                                             density=part.density)
    if scene.can_render():
        b.add_visual_from_file(str(catalog.mesh_path(part.id)), material=list(part.color))
    return b


def build_part(scene, catalog: Catalog, part_id: str, name: str, pose: sapien.Pose, kinematic: bool = False):
    b = part_builder(scene, catalog, catalog.part(part_id))
    b.initial_pose = pose
    return b.build_kinematic(name) if kinematic else b.build(name)


def rigid_component(actor):
    """The PhysX rigid body (dynamic or kinematic) behind a single-scene ManiSkill actor."""
    return actor._objs[0].find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)


def static_component(actor):
    """The PhysX static body behind a single-scene ManiSkill actor (the table)."""
    return actor._objs[0].find_component_by_type(sapien.physx.PhysxRigidStaticComponent)


def actor_pose(actor) -> np.ndarray:
    """(7,) float64 [x y z qw qx qy qz] of a single-scene ManiSkill actor, read from its SAPIEN
    entity (the same float32 values as `actor.pose.raw_pose[0]`, without the torch round trip)."""
    pose = actor._objs[0].pose
    return np.concatenate([pose.p, pose.q]).astype(np.float64)


def build_table(scene, friction: float = TABLE_FRICTION, center=(0.0, 0.0), half_xy=TABLE_HALF[:2]):
    """A static slab whose top face is z = 0."""
    b = scene.create_actor_builder()
    mat = sapien.physx.PhysxMaterial(static_friction=friction, dynamic_friction=friction, restitution=0.0)
    pose = sapien.Pose(p=[center[0], center[1], -TABLE_HALF[2]])
    half = (half_xy[0], half_xy[1], TABLE_HALF[2])
    b.add_box_collision(pose, half_size=half, material=mat)
    if scene.can_render():
        b.add_box_visual(pose, half_size=half, material=[0.82, 0.82, 0.8])
    b.initial_pose = sapien.Pose()
    return b.build_static("table")
