"""Lighter visual meshes for robots: the same shapes with fewer triangles, for the CPU renderer.

The stock Panda's visual meshes hold ~136k triangles. On the CPU Vulkan renderer (lavapipe)
vertex work is a fixed cost per camera independent of the resolution: with the posed tool arm in
view, four 128x128 cameras took ~140 ms per observation, and ~19 ms with the arm hidden
(benchmarks/trials.py, docs/results.md). The arm only occludes the furniture (segmentation keeps
the furniture's pixels), so a quadric-decimated copy of each visual mesh (fast-simplification via
trimesh's conventions: same vertices' hull, same materials, same local poses) keeps its silhouette
within a few millimetres at a fraction of the cost. Collision shapes are untouched.
"""
from __future__ import annotations

import fast_simplification
import numpy as np
import sapien
import trimesh

MIN_TRIANGLES = 64  # a part with fewer triangles is kept as it is


def _decimated(vertices: np.ndarray, triangles: np.ndarray, keep: float) -> tuple[np.ndarray, np.ndarray]:
    if len(triangles) <= MIN_TRIANGLES:
        return vertices, triangles
    # mesh files repeat a vertex per face corner (for normals and uvs): weld first, or the
    # decimation sees thousands of disconnected triangles and tears the surface apart
    welded = trimesh.Trimesh(vertices, triangles, process=False)
    welded.merge_vertices(merge_tex=True, merge_norm=True)
    target = max(MIN_TRIANGLES, int(len(triangles) * keep))
    v, f = fast_simplification.simplify(np.asarray(welded.vertices, dtype=np.float32),
                                        np.asarray(welded.faces, dtype=np.int64),
                                        target_reduction=max(0.0, 1.0 - target / len(welded.faces)))
    return np.asarray(v, dtype=np.float32), np.asarray(f, dtype=np.uint32)


def _decimated_pieces(shape, keep: float) -> list[tuple[int, int, object]]:
    """(triangles before, after, decimated shape) for each part of a triangle-mesh render shape."""
    pieces = []
    for part in shape.parts:
        tri = np.asarray(part.triangles)
        v, f = _decimated(np.asarray(part.vertices), tri, keep)
        normals = trimesh.Trimesh(v, f, process=False).vertex_normals.astype(np.float32)
        piece = sapien.render.RenderShapeTriangleMesh(v, f, normals, np.zeros((len(v), 2), np.float32), part.material)
        piece.local_pose = shape.local_pose
        piece.set_scale(shape.scale)
        pieces.append((len(tri), len(f), piece))
    return pieces


def simplify_visuals(links, keep: float = 0.1, cache: dict | None = None) -> tuple[int, int]:
    """Replace the render shapes of every link (ManiSkill Link wrappers) by decimated copies keeping
    about `keep` of their triangles. Returns the triangle counts (before, after). `cache` (a dict
    owned by the caller) keeps the decimated shapes per (link, shape, keep), so a robot that is
    rebuilt at every reset is decimated once (~0.2 s for the Panda) and later builds attach clones
    of them (a clone shares the uploaded mesh, material, local pose and scale: microseconds).
    A cached shape's parts are never read again: `shape.parts` copies the full-detail mesh
    (~29 ms per reset for the two robots, measured)."""
    if not 0.0 < keep <= 1.0:
        raise ValueError(f"keep must be in (0, 1], got {keep}")
    before = after = 0
    for link in links:
        for obj in link._objs:
            entity = obj.entity
            old = entity.find_component_by_type(sapien.render.RenderBodyComponent)
            if old is None:
                continue
            new = sapien.render.RenderBodyComponent()
            new.name = old.name
            for si, shape in enumerate(old.render_shapes):
                if not isinstance(shape, sapien.render.RenderShapeTriangleMesh):
                    new.attach(shape.clone())
                    continue
                key = (link.name, si, keep)
                pieces = cache.get(key) if cache is not None else None
                if pieces is None:
                    pieces = _decimated_pieces(shape, keep)
                    if cache is not None:
                        cache[key] = pieces
                for n_before, n_after, piece in pieces:
                    before += n_before
                    after += n_after
                    new.attach(piece.clone())
            entity.remove_component(old)
            entity.add_component(new)
    return before, after
