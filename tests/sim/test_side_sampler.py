"""The side sampler and the hybrid sampler's third source, on real screw observations and a real
small generation: side-facing points approached from the side, deterministic per seed, earlier
failures avoided; side_weight 0 leaves the two-source sampler (and datasets <= 3.0.0) as they were;
the random source's tilt widened by random_max_tilt, its default leaving datasets as they were."""
from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

from a3d_bench.workflows.generate import GenerateConfig, generate
from a3d_bench.data.schema import DatasetError
from a3d_bench.data.store import read_manifest
from a3d_bench.methods import ContextEntry, make_method
from a3d_bench.tasks.support import make_action


@pytest.fixture(scope="module")
def observations():
    from a3d_bench.eval.runner import make_env

    env = make_env("screw", "train")
    try:
        return [env.reset(seed=s)[0] for s in (11, 12, 13)]
    finally:
        env.close()


def _angle_deg(a, b) -> float:
    return float(np.degrees(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))))


def test_side_supports_are_on_side_faces_and_come_from_the_side(observations):
    m = make_method("side", seed=0)
    for k, obs in enumerate(observations):
        m.reset(k)
        pts = obs.base_points
        for _ in range(5):
            a = m.act(obs, []).action
            i = int(np.argmin(np.linalg.norm(pts[:, :3] - a.point, axis=1)))
            n = pts[i, 3:6]
            assert abs(n[2]) <= 0.5 + 1e-6, f"support on a face with normal {n}"
            d = a.direction
            assert d[2] >= 0.0  # never from below the table
            # the normal's horizontal part raised 45 deg, then tilted by <= 20 deg
            h = np.array([n[0], n[1], 0.0]) / np.linalg.norm(n[:2])
            want = np.cos(np.radians(45)) * h + np.sin(np.radians(45)) * np.array([0.0, 0.0, 1.0])
            assert _angle_deg(d, want) <= 20.0 + 1e-3


def test_side_sampler_is_deterministic_and_avoids_failed_supports(observations):
    obs = observations[0]
    a, b = make_method("side", seed=3), make_method("side", seed=3)
    a.reset(7), b.reset(7)
    first = [a.act(obs, []).action.point for _ in range(3)]
    assert all(np.allclose(x, y) for x, y in zip(first, [b.act(obs, []).action.point for _ in range(3)]))
    failed = first[0]
    ctx = [ContextEntry(obs, make_action(failed, [0.0, 0.0, 1.0]), np.eye(4)[:3], 0.03, 6.0, "displaced", np.zeros(6))]
    for _ in range(10):
        p = a.act(obs, ctx).action.point
        assert np.linalg.norm(p - failed) >= 0.05


def test_hybrid_side_weight_zero_draws_as_the_two_source_sampler(observations):
    obs = observations[1]
    old_rule = lambda ep: ["random" if u < 0.5 else "heuristic"  # noqa: E731 - the <= 3.0.0 sampler's draws
                           for u in np.random.default_rng([0, ep, 3]).random(8)]
    for ep in (0, 1):
        h = make_method("hybrid", seed=0, random_weight=0.5)
        h.reset(ep)
        sources = []
        for _ in range(8):
            h.act(obs, [])
            sources.append(h.last_source)
        assert sources == old_rule(ep)
    h = make_method("hybrid", seed=0, random_weight=0.4, side_weight=0.4)
    h.reset(0)
    seen = set()
    for _ in range(30):
        h.act(obs, [])
        seen.add(h.last_source)
    assert seen == {"random", "side", "heuristic"}


@pytest.mark.parametrize("kwargs, match", [
    ({"random_weight": 0.5, "side_weight": 0.6}, r"side_weight must be in \[0, 1 - random_weight\] = \[0, 0.5\]"),
    ({"random_weight": 0.5, "side_weight": -0.1}, "side_weight.* must be in"),
])
def test_bad_side_weight_is_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_method("hybrid", **kwargs)
    with pytest.raises(DatasetError, match=match):
        GenerateConfig("screw", **kwargs)
    with pytest.raises(DatasetError, match="applies to the hybrid sampler only"):
        GenerateConfig("screw", sampler="random", side_weight=0.2)


def test_generation_with_side_weight_records_it_and_zero_keeps_the_old_identity(tmp_path):
    assert "side_weight" not in GenerateConfig("screw", samples=4).identity()
    d = generate(GenerateConfig("screw", "train", samples=4, seed=2, out=str(tmp_path), side_weight=0.5),
                 progress=False)
    man = read_manifest(d)
    assert man["config"]["side_weight"] == 0.5
    with h5py.File(d / "data.h5", "r") as f:
        assert json.loads(f.attrs["config"])["side_weight"] == 0.5
        assert set(f["sampler"][...].astype(str)) <= {"random", "side", "heuristic"}
    card = (d / "README.md").read_text()
    assert "--random-weight 0.5 --side-weight 0.5 --seed 2" in card and "side weight 0.5" in card


def test_random_max_tilt_widens_the_random_source_and_its_default_keeps_the_old_draws(observations):
    obs = observations[0]
    pts = obs.base_points.astype(np.float64)
    normal_at = lambda p: pts[np.argmin(np.linalg.norm(pts[:, :3] - p, axis=1)), 3:6]  # noqa: E731

    def tilts(**kwargs) -> np.ndarray:
        h = make_method("hybrid", seed=0, random_weight=1.0, **kwargs)
        h.reset(4)
        actions = [h.act(obs, []).action for _ in range(60)]
        return np.array([_angle_deg(a.direction, normal_at(a.point)) for a in actions])

    default, wide = tilts(), tilts(random_max_tilt=75.0)
    assert default.max() <= 30.0 + 1e-6 and np.array_equal(default, tilts(random_max_tilt=30.0))
    assert wide.max() > 45.0 and (wide > 30.0).mean() > 0.3, np.round(wide, 1)
    assert "random_max_tilt" not in make_method("hybrid").config()
    assert make_method("hybrid", random_max_tilt=60.0).config()["random_max_tilt"] == 60.0
    assert "random_max_tilt" not in GenerateConfig("push", samples=4).identity()
    cfg = GenerateConfig("push", samples=4, random_max_tilt=60.0)
    assert cfg.identity()["random_max_tilt"] == 60.0 and cfg.sampler_kwargs["random_max_tilt"] == 60.0
    from a3d_bench.data.store import reproduce_command

    assert "--random-weight 0.5 --random-max-tilt 60.0 --seed 0" in reproduce_command(cfg.identity(), "1.0.0")
    with pytest.raises(DatasetError, match=r"random_max_tilt must be in \[0, 90\] deg, got 95"):
        GenerateConfig("push", random_max_tilt=95)
    with pytest.raises(DatasetError, match="applies to the hybrid sampler only"):
        GenerateConfig("push", sampler="heuristic", random_max_tilt=60.0)
