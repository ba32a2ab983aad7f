"""Decimated robot visuals (sim/visual_lod.py): far fewer triangles, the same silhouette, and a
clear error for a bad `robot_mesh_detail`."""
from __future__ import annotations

import numpy as np
import pytest
import sapien

from a3d_bench.eval.runner import make_env
from a3d_bench.errors import ConfigError
from a3d_bench.tasks import TaskConfig


def link_meshes(robot) -> dict[str, tuple[int, np.ndarray]]:
    """Per link: triangle count and the (2, 3) box of its visual vertices in the link frame."""
    out = {}
    for link in robot.get_links():
        rb = link._objs[0].entity.find_component_by_type(sapien.render.RenderBodyComponent)
        if rb is None:
            continue
        n, pts = 0, []
        for shape in rb.render_shapes:
            T = shape.local_pose.to_transformation_matrix()
            for part in shape.parts:
                v = np.asarray(part.vertices) * np.asarray(shape.scale)
                pts.append(v @ T[:3, :3].T + T[:3, 3])
                n += len(part.triangles)
        if pts:
            allp = np.concatenate(pts)
            out[link.name] = (n, np.stack([allp.min(0), allp.max(0)]))
    return out


def test_decimated_arm_keeps_its_shape_with_a_tenth_of_the_triangles():
    meshes = {}
    for detail in (1.0, 0.1):
        env = make_env("push", "train", {"robot_mesh_detail": detail})
        try:
            env.reset(seed=0)
            meshes[detail] = link_meshes(env.unwrapped.tool.robot)
        finally:
            env.close()
    stock, light = meshes[1.0], meshes[0.1]
    assert stock.keys() == light.keys()
    n_stock = sum(n for n, _ in stock.values())
    n_light = sum(n for n, _ in light.values())
    assert n_stock > 100_000 and n_light < 0.15 * n_stock, (n_stock, n_light)
    for name in stock:
        assert np.abs(stock[name][1] - light[name][1]).max() < 0.005, name  # the same extent within 5 mm


def test_a_rebuilt_arm_gets_the_same_decimated_meshes_from_the_cache():
    env = make_env("push", "train")
    try:
        env.reset(seed=0)
        first = link_meshes(env.unwrapped.tool.robot)
        env.reset(seed=1)  # a new scene: the robot is rebuilt and its visuals are cached clones
        again = link_meshes(env.unwrapped.tool.robot)
    finally:
        env.close()
    assert first.keys() == again.keys()
    for name in first:
        assert first[name][0] == again[name][0], name
        assert np.array_equal(first[name][1], again[name][1]), name


@pytest.mark.parametrize("bad", [0.0, -0.5, 1.5])
def test_bad_mesh_detail_is_a_clear_error(bad):
    with pytest.raises(ConfigError, match="robot_mesh_detail"):
        TaskConfig(robot_mesh_detail=bad)
