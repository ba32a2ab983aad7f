"""The support gripper's collision geometry as convex pieces in the hand frame, read from its URDF.

No simulator: the Panda hand's collision mesh (whose convex hull is what PhysX collides) and the
finger boxes of `panda_v2_gripper.urdf`, with the fingers opened by `finger` metres along the
hand's y. A method can then ask whether a support start pose would put the gripper inside the
observed cloud (methods/start_pose.py) without touching the scene, which only the executor may.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

TCP_OFFSET = 0.1034  # hand origin -> TCP along the hand's z (approach) axis


@dataclass(frozen=True)
class ConvexPiece:
    """A convex solid {x : normals @ x <= offsets} in the hand frame, with its vertices."""
    name: str
    normals: np.ndarray   # (F, 3) outward unit normals
    offsets: np.ndarray   # (F,)
    vertices: np.ndarray  # (V, 3)


def _urdf_path() -> Path:
    from mani_skill.agents.robots.floating_panda_gripper import FloatingPandaGripper

    return Path(FloatingPandaGripper.urdf_path)


def _rpy_matrix(rpy) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx  # URDF: fixed-axis roll, pitch, yaw


def _origin(elem) -> tuple[np.ndarray, np.ndarray]:
    o = elem.find("origin")
    if o is None:
        return np.eye(3), np.zeros(3)
    xyz = np.array([float(v) for v in o.get("xyz", "0 0 0").split()])
    rpy = np.array([float(v) for v in o.get("rpy", "0 0 0").split()])
    return _rpy_matrix(rpy), xyz


def _box_piece(name: str, size: np.ndarray, rot: np.ndarray, pos: np.ndarray) -> ConvexPiece:
    half = size / 2
    normals = np.concatenate([rot.T, -rot.T])               # the box's axes in the hand frame, both signs
    offsets = np.concatenate([half, half]) + normals @ pos
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    return ConvexPiece(name, normals, offsets, corners @ rot.T + pos)


def _hull_piece(name: str, mesh_path: Path) -> ConvexPiece:
    import trimesh

    hull = trimesh.load(mesh_path, force="mesh").convex_hull
    normals = np.asarray(hull.face_normals, dtype=np.float64)  # coplanar faces repeat a plane: harmless
    offsets = np.einsum("fi,fi->f", normals, np.asarray(hull.triangles[:, 0], dtype=np.float64))
    return ConvexPiece(name, normals, offsets, np.asarray(hull.vertices, dtype=np.float64))


@lru_cache(maxsize=8)
def gripper_pieces(finger: float) -> tuple[ConvexPiece, ...]:
    """The hand's hull and every finger box, fingers opened `finger` m each (the URDF's joint range
    is [0, 0.04]; the support's "closed" target -0.01 is clamped to 0 by the joint limit)."""
    path = _urdf_path()
    root = ET.parse(path).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    joints = {j.find("child").get("link"): j for j in root.findall("joint")}
    q = float(np.clip(finger, 0.0, 0.04))
    pieces: list[ConvexPiece] = []
    for col in links["panda_hand"].findall("collision"):
        mesh = col.find("geometry/mesh")
        pieces.append(_hull_piece("panda_hand", path.parent / mesh.get("filename")))
    for name in ("panda_leftfinger", "panda_rightfinger"):
        j = joints[name]
        j_rot, j_pos = _origin(j)
        axis = np.array([float(v) for v in j.find("axis").get("xyz").split()])
        link_pos = j_pos + j_rot @ axis * q
        for col in links[name].findall("collision"):
            box = col.find("geometry/box")
            if box is None:
                continue
            c_rot, c_pos = _origin(col)
            size = np.array([float(v) for v in box.get("size").split()])
            pieces.append(_box_piece(name, size, j_rot @ c_rot, link_pos + j_rot @ c_pos))
    return tuple(pieces)
