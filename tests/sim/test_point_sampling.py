"""The one farthest-point sampler (a3d_bench/point_sampling.py): exact farthest-point order against
a plain loop, whole-cloud order before any repeat for clouds smaller than N, determinism, the
batched form the model uses, and the property on a real observation of a small part."""
from __future__ import annotations

import numpy as np
import pytest
import torch

from a3d_bench.point_sampling import farthest_point_order, farthest_point_sample


def plain_fps(xyz: np.ndarray, n: int, start: int) -> np.ndarray:
    """Reference: n sequential steps, each taking the point farthest from those already taken."""
    d = np.full(len(xyz), np.inf)
    out, cur = [start], start
    for _ in range(n - 1):
        d = np.minimum(d, ((xyz - xyz[cur]) ** 2).sum(-1))
        cur = int(d.argmax())
        out.append(cur)
    return np.array(out)


def assert_fps_order(xyz: np.ndarray, order: np.ndarray) -> None:
    """Each point of `order` is (one of) the farthest from the points before it."""
    d = ((xyz - xyz[order[0]]) ** 2).sum(-1)
    for i in order[1:]:
        assert d[i] >= d.max() - 1e-9, "not the farthest remaining point"
        d = np.minimum(d, ((xyz - xyz[i]) ** 2).sum(-1))


@pytest.mark.parametrize("m", [3000, 200, 31, 5])
def test_exact_farthest_point_order(m):
    xyz = np.random.default_rng(m).random((m, 3)).astype(np.float32)
    n = min(m, 500)
    order = farthest_point_order(xyz, n, start=7)
    assert len(set(order.tolist())) == n
    assert np.array_equal(order, plain_fps(xyz.astype(np.float32), n, int(order[0])))


def test_a_cloud_smaller_than_n_comes_whole_in_fps_order_then_repeats():
    xyz = np.random.default_rng(1).random((700, 3)).astype(np.float32)
    order = farthest_point_order(xyz, 2048, start=3)
    assert order.shape == (2048,)
    assert sorted(order[:700].tolist()) == list(range(700)), "every point once before any repeat"
    assert_fps_order(xyz, order[:700])
    assert np.array_equal(order[700:1400], order[:700]) and np.array_equal(order[1400:], order[:648])
    # the prefix property the model relies on: a prefix is the farthest-point sample of its size
    assert np.array_equal(order[:128], farthest_point_order(xyz, 128, start=3))


def test_deterministic_and_the_start_matters():
    xyz = np.random.default_rng(2).random((5000, 3))
    a, b = farthest_point_order(xyz, 256, 11), farthest_point_order(xyz, 256, 11)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, farthest_point_order(xyz, 256, 12))


def test_tiny_and_bad_inputs():
    assert farthest_point_order(np.zeros((1, 3)), 4).tolist() == [0, 0, 0, 0]
    line = np.array([[0.0, 0, 0], [0.1, 0, 0], [1.0, 0, 0], [0.5, 0, 0]])
    assert farthest_point_order(line, 3, 0).tolist() == [0, 2, 3]
    with pytest.raises(ValueError, match="empty"):
        farthest_point_order(np.zeros((0, 3)), 4)
    with pytest.raises(ValueError, match=">= 1"):
        farthest_point_order(line, 0)


def test_batched_form_is_the_same_sampler_per_row():
    xyz = torch.rand(3, 400, 3)
    idx = farthest_point_sample(xyz, 64)
    assert idx.shape == (3, 64) and idx.dtype == torch.long
    for b in range(3):
        assert np.array_equal(idx[b].numpy(), farthest_point_order(xyz[b].numpy(), 64, 0))


def test_model_and_observation_share_the_sampler():
    from a3d_bench.models import inputs, pointnet2
    from a3d_bench.tasks import observation

    assert pointnet2.farthest_point_sample is farthest_point_sample
    assert inputs.farthest_point_sample is farthest_point_sample
    assert observation.farthest_point_order is farthest_point_order


def test_small_part_of_a_real_observation_is_in_fps_order():
    """Screw on desks: the leg (operated part) shows fewer visible points than N = 2048, so its
    cloud is the whole visible leg in farthest-point order, then repeated (v0.2 returned pixel
    order plus random repeats here, so a 128-point prefix was one end of the leg)."""
    from a3d_bench.eval.runner import make_env

    env = make_env("screw", "train")
    try:
        obs, _ = env.reset(seed=4)
    finally:
        env.close()
    leg = obs.points[1, :, :3].astype(np.float64)
    distinct = [i for i in range(1, len(leg)) if np.array_equal(leg[i], leg[0])]
    assert distinct, "the leg has more visible points than N: pick a seed with a smaller part"
    m = distinct[0]
    assert len(np.unique(leg[:m], axis=0)) == m
    assert np.array_equal(leg[m:2 * m], leg[:m]) or 2 * m > len(leg)
    assert_fps_order(leg[:m], np.arange(m))
    prefix = leg[:128]  # spread over the whole leg, not one end of it
    assert np.ptp(prefix[:, 2]) > 0.8 * np.ptp(leg[:m, 2])
