"""Physics couplings between base and operated parts: a D6 joint with one free axis whose
velocity drive has a force limit, acting as a slip clutch (thread or rail friction).

PhysX D6 drive force limits are impulses per physics step, hence the `* dt` below.
"""
from __future__ import annotations

import numpy as np
import sapien

from ..geometry import mat_to_quat
from ..sim.builders import rigid_component

BIG = 1e10


def frame_with_x_along(axis) -> list[float]:
    """Quaternion (wxyz) of a frame whose x-axis is `axis` (D6 twist/slide axis is the joint x)."""
    x = np.asarray(axis, dtype=float)
    x /= np.linalg.norm(x)
    ref = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    y = np.cross(ref, x)
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    return mat_to_quat(np.stack([x, y, z], axis=1)).tolist()


ANGULAR_LOCK = (1e5, 1e3)  # N m / rad, N m s / rad


def make_d6(scene, base, base_local: sapien.Pose, other, other_local: sapien.Pose):
    """A D6 joint with every axis locked (free axes are opened by the caller).

    Translations are locked with zero-width limits. SAPIEN 3.0's cone/pyramid limits left the
    swing free in our measurements (and a zero twist limit was soft: 2.3 deg under 20 N m), so
    rotations are held by stiff angular drives to the identity instead (0.01 deg under 20 N m).
    """
    drive = scene.create_drive(base, base_local, other, other_local)
    px = drive._objs[0]
    for setter in (px.set_limit_x, px.set_limit_y, px.set_limit_z):
        setter(0.0, 0.0)
    px.set_drive_property_swing(*ANGULAR_LOCK)
    px.set_drive_property_twist(*ANGULAR_LOCK)
    px.set_drive_target(sapien.Pose())
    return px


def screw_joint(scene, base, operated, anchor, axis, operated_pos, torque: float, dt: float):
    """Operated part pinned to the base on the screw axis; twist free with thread friction `torque`."""
    q = frame_with_x_along(axis)
    j = make_d6(scene, base, sapien.Pose(p=list(anchor), q=q), operated,
                sapien.Pose(p=list(np.asarray(anchor) - np.asarray(operated_pos)), q=q))
    j.set_drive_property_twist(0.0, BIG, torque * dt)
    j.set_drive_velocity_target(np.zeros(3, dtype=np.float32), np.zeros(3, dtype=np.float32))
    return j


def set_twist_friction(joint, torque: float, dt: float) -> None:
    """Change a screw joint's thread friction (N m) in a live scene."""
    joint.set_drive_property_twist(0.0, BIG, torque * dt)


def rail_frame(axis) -> list[float]:
    """Quaternion (wxyz) of a rail joint frame: x up (the D6 twist = the base's yaw about the rail
    carriage), z along the horizontal rail `axis` (the free, friction-driven slide)."""
    z = np.asarray(axis, dtype=float)
    z /= np.linalg.norm(z)
    x = np.array([0.0, 0.0, 1.0])
    if abs(z @ x) > 1e-6:
        raise ValueError(f"rail axis {axis} is not horizontal")
    return mat_to_quat(np.stack([x, np.cross(z, x), z], axis=1)).tolist()


def rail_joint(scene, base, operated, axis, operated_pos, force: float, dt: float, yaw_stiffness: float,
               lateral_play: float = 0.0):
    """Operated part on rails along `axis` (base frame) with rail friction `force`. The rails' play:
    the base may shift across the rail by up to `lateral_play` (m, either way) and yaw about the
    carriage against `yaw_stiffness` (N m / rad); every other relative motion is locked."""
    q = rail_frame(axis)
    j = make_d6(scene, base, sapien.Pose(p=list(operated_pos), q=q), operated, sapien.Pose(q=q))
    j.set_limit_z(-BIG, BIG)
    if lateral_play > 0:
        j.set_limit_y(-lateral_play, lateral_play)
    set_rail_friction(j, force, dt)
    j.set_drive_property_twist(yaw_stiffness, 0.1 * yaw_stiffness + 0.05)
    j.set_drive_velocity_target(np.zeros(3, dtype=np.float32), np.zeros(3, dtype=np.float32))
    return j


def set_rail_friction(joint, force: float, dt: float) -> None:
    """Change a rail joint's friction (N) in a live scene."""
    joint.set_drive_property_z(0.0, BIG, force * dt)


def set_kinematic_target(actor, pose: sapien.Pose) -> None:
    rigid_component(actor).set_kinematic_target(pose)


def ball_joint(scene, holder, holder_local: sapien.Pose, body, body_local: sapien.Pose):
    """A point-to-point grasp: translations locked, rotations free (a pinch the body can swing in)."""
    drive = scene.create_drive(holder, holder_local, body, body_local)
    px = drive._objs[0]
    for setter in (px.set_limit_x, px.set_limit_y, px.set_limit_z):
        setter(0.0, 0.0)
    return px


def remove_joint(px) -> None:
    px.entity.remove_component(px)
