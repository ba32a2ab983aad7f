"""Triangle meshes (trimesh) for the primitives: the visual mesh of a part and convex prism hulls."""
from __future__ import annotations

import numpy as np
import trimesh

from .spec import PartSpec, Primitive


def prism_mesh(polygon, half_height: float, center) -> trimesh.Trimesh:
    """A convex polygon extruded along z, triangulated as fans (deterministic, watertight)."""
    poly = np.asarray(polygon, dtype=float)
    k = len(poly)
    bottom = np.c_[poly, np.full(k, -half_height)]
    top = np.c_[poly, np.full(k, half_height)]
    verts = np.vstack([bottom, top]) + np.asarray(center)
    faces = []
    for i in range(1, k - 1):
        faces.append([0, i + 1, i])              # bottom faces down
        faces.append([k, k + i, k + i + 1])      # top faces up
    for i in range(k):
        j = (i + 1) % k
        faces += [[i, j, k + j], [i, k + j, k + i]]
    return trimesh.Trimesh(verts, np.asarray(faces), process=False)


def primitive_mesh(p: Primitive) -> trimesh.Trimesh:
    if p.kind == "box":
        m = trimesh.creation.box(extents=2 * np.asarray(p.size))
    elif p.kind == "cylinder":
        m = trimesh.creation.cylinder(radius=p.size[0], height=2 * p.size[1], sections=40)
    elif p.kind == "sphere":
        m = trimesh.creation.icosphere(subdivisions=2, radius=p.size[0])
    else:
        return prism_mesh(p.polygon, p.size[0], p.pos)
    m.apply_translation(p.pos)
    return m


def part_mesh(part: PartSpec) -> trimesh.Trimesh:
    return trimesh.util.concatenate([primitive_mesh(p) for p in part.primitives])


def obj_bytes(mesh: trimesh.Trimesh) -> bytes:
    """OBJ text with fixed precision, so identical geometry gives identical bytes."""
    v = np.asarray(mesh.vertices)
    f = np.asarray(mesh.faces) + 1
    lines = ["# a3d-bench part mesh"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in v]
    lines += [f"f {a} {b} {c}" for a, b, c in f]
    return ("\n".join(lines) + "\n").encode()
