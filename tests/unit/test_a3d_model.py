"""The A3D networks at small size: shapes, value ranges, the context attention and its mask,
the geometry helpers, batch-norm fusion, and the real top-K of the affordance target."""
from __future__ import annotations

import numpy as np
import pytest
import torch

from a3d_bench.errors import ConfigError
from a3d_bench.models.config import A3DConfig
from a3d_bench.models.inputs import build_inputs
from a3d_bench.point_sampling import farthest_point_sample
from a3d_bench.models.networks import A3DModel
from a3d_bench.models.pointnet2 import ball_query, compute_geometry, fuse_batchnorm, \
    level_npoints, split_sizes, three_nn
from a3d_bench.training.losses import affordance_target, topk_mean

CFG = A3DConfig(n_points=256, top_k=8, proposals=5, aff_points=4, aff_directions=6, aff_topk=2)


def fake_batch(b=3, cfg=CFG, ctx=True, seed=0):
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-0.2, 0.2, (b, 2, 300, 6)).astype(np.float32)
    pts[..., 3:] /= np.linalg.norm(pts[..., 3:], axis=-1, keepdims=True)
    h = cfg.horizon - 1
    kw = {}
    if ctx:
        kw = dict(ctx_point=pts[:, 0, :h, :3], ctx_direction=np.tile([0, 0, 1.0], (b, h, 1)),
                  ctx_m=rng.normal(size=(b, h, 12)), ctx_mask=np.array([[True, False]] * b),
                  ctx_motion=rng.normal(scale=0.02, size=(b, h, 6)))
    return build_inputs(pts, np.full(b, 2), pts[:, 1, 0, :3], cfg, pts[:, 0, 7, :3],
                        np.tile([0, 0, 1.0], (b, 1)), fps_ordered=False, **kw)


@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    return A3DModel(CFG).eval()


def test_input_shapes_and_indices():
    x = fake_batch()
    assert x["points"].shape == (3, 256, 7)
    assert x["is_base"][:, : CFG.n_base].all() and not x["is_base"][:, CFG.n_base:].any()
    assert x["is_base"].gather(1, x["sp_idx"][:, None]).all(), "the support index must be a base point"
    assert torch.allclose(x["points"][:, : CFG.n_base, :3].mean(1), torch.zeros(3), atol=1e-5), "centred on the base"
    assert x["ctx_mask"].tolist() == [[True, False]] * 3


def test_module_shapes_and_ranges(model):
    x = fake_batch()
    s = model.scoring.scene(x)
    assert s.F.shape == (3, 256, CFG.feature_dim) and s.f_I.shape == (3, CFG.context_dim)
    sc = model.scoring.score(s, x["sp_idx"][:, None].expand(3, 5), torch.nn.functional.normalize(
        torch.randn(3, 5, 3), dim=-1))
    assert sc.shape == (3, 5) and (sc >= 0).all() and (sc <= 1).all()
    aff = model.affordance.affordance(model.affordance.scene(x))
    assert aff.shape == (3, 256) and (aff >= 0).all() and (aff <= 1).all()
    d = model.proposal.sample(model.proposal.scene(x), x["sp_idx"][:, None], 7)
    assert d.shape == (3, 1, 7, 3) and torch.allclose(d.norm(dim=-1), torch.ones(3, 1, 7), atol=1e-5)
    rec, mu, logvar = model.proposal.forward_vae(model.proposal.scene(x), x["sp_idx"][:, None], x["direction"][:, None])
    assert rec.shape == (3, 1, 3) and mu.shape == logvar.shape == (3, 1, CFG.latent_dim)


def test_grouped_scoring_and_sampling_equal_the_plain_forms(model):
    x = fake_batch()
    s = model.scoring.scene(x)
    idx = torch.tensor([[0, 3], [1, 2], [5, 5]])
    dirs = torch.nn.functional.normalize(torch.randn(3, 2, 4, 3), dim=-1)
    grouped = model.scoring.score_grouped(s, idx, dirs)
    flat = model.scoring.score(s, idx.unsqueeze(-1).expand(3, 2, 4).reshape(3, 8), dirs.reshape(3, 8, 3))
    assert torch.allclose(grouped.reshape(3, 8), flat, atol=1e-6)
    sp = model.proposal.scene(x)
    a = model.proposal.sample(sp, idx, 4, torch.Generator().manual_seed(1))
    z = torch.randn(3, 2, 4, CFG.latent_dim, generator=torch.Generator().manual_seed(1))
    cond = model.proposal.point_condition(sp, idx).unsqueeze(2).expand(3, 2, 4, -1)
    assert torch.allclose(a, model.proposal.decode(cond, z), atol=1e-5)


def test_decide_returns_k_times_m_candidates_on_base_points(model):
    x = {k: v[:1] for k, v in fake_batch().items()}
    out = model.decide(x, generator=torch.Generator().manual_seed(0))
    assert out["candidate_score"].shape == (1, CFG.top_k * CFG.proposals)
    assert x["is_base"][0, out["point_idx"][0]]
    assert out["direction"][0, 2] >= 0, "the gripper comes from above the table"
    assert out["score"][0] == out["candidate_score"].max()
    no_topk = model.decide(x, use_topk=False, generator=torch.Generator().manual_seed(0))
    assert no_topk["candidate_idx"].unique().numel() == 1, "w/o Top-K samples all proposals at one point"
    assert no_topk["candidate_idx"][0, 0] == out["affordance"].argmax()
    assert no_topk["candidate_score"].shape == (1, CFG.argmax_proposals), "the paper's w/o Top-K: 100 proposals"
    again = model.decide(x, generator=torch.Generator().manual_seed(0))
    assert torch.equal(again["candidate_score"], out["candidate_score"]), "deterministic given the generator"


def test_attention_is_the_hand_computed_weighted_average(model):
    ext = model.scoring.context
    f = torch.randn(2, 3, CFG.context_dim)
    mask = torch.tensor([[True, True, False], [True, False, False]])
    pooled, w = ext.aggregate(f, mask)
    for b in range(2):
        real = mask[b].nonzero()[:, 0]
        wi = torch.sigmoid(ext.attention(f[b, real])).squeeze(-1)
        expect = (wi[:, None] * f[b, real]).sum(0) / wi.sum()
        assert torch.allclose(pooled[b], expect, atol=1e-6)
    assert (w[~mask] == 0).all()


def test_empty_context_is_masked_not_fed_as_zeros(model):
    x = fake_batch()
    x["ctx_mask"][:] = False
    base = model.scoring.scene(x)
    y = dict(x)
    y["ctx_m"] = torch.randn_like(x["ctx_m"]) * 10
    y["ctx_direction"] = torch.randn_like(x["ctx_direction"])
    y["ctx_idx"] = torch.randint(0, CFG.n_base, x["ctx_idx"].shape)
    other = model.scoring.scene(y)
    assert torch.equal(base.f_I, other.f_I), "padding values must not leak through an all-false mask"
    assert torch.allclose(base.f_I, model.scoring.context.empty.expand_as(base.f_I))
    with_ctx = model.scoring.scene(fake_batch())
    assert not torch.allclose(with_ctx.f_I, base.f_I), "a real context entry must change f_I"


def test_topk_mean_and_affordance_target_use_a_real_top_k(model, monkeypatch):
    s = torch.tensor([[0.1, 0.9, 0.3, 0.8, 0.2, 0.0]])
    assert torch.isclose(topk_mean(s, 2), torch.tensor([0.85])).all()
    x = fake_batch(b=1)
    known = torch.tensor([0.0, 1.0, 0.5, 0.25, 0.75, 0.1])  # aff_directions = 6 scores per point

    def fake_score(scene, idx, dirs):
        assert dirs.shape[2] == len(known)
        return known.expand(*dirs.shape[:3])

    monkeypatch.setattr(model.scoring, "score_grouped", fake_score)
    t = affordance_target(model, x, torch.tensor([[0, 5, 9]]))
    assert torch.allclose(t, torch.full((1, 3), (1.0 + 0.75) / 2)), "mean of the top-2, not of all 6 (0.433)"


def test_ball_query_matches_brute_force():
    g = torch.Generator().manual_seed(1)
    xyz = torch.rand(2, 50, 3, generator=g)
    centers = xyz[:, :5]
    idx = ball_query(xyz, centers, 0.3, 8)
    for b in range(2):
        for s in range(5):
            d = (xyz[b] - centers[b, s]).norm(dim=-1)
            inside = (d <= 0.3).nonzero()[:, 0][:8].tolist()
            got = idx[b, s].tolist()
            assert got[: len(inside)] == inside and set(got[len(inside):]) <= {inside[0]}


def test_level_sizes_follow_the_authors_table_scaled_to_the_input():
    assert level_npoints(CFG.sa, 4096) == [1024, 256, 64, 16]
    assert level_npoints(CFG.sa, 512) == [128, 32, 8, 2]


def test_fps_and_interpolation():
    xyz = torch.tensor([[[0.0, 0, 0], [0.1, 0, 0], [1.0, 0, 0], [0.5, 0, 0]]])
    assert farthest_point_sample(xyz, 3).tolist() == [[0, 2, 3]]
    idx, w = three_nn(xyz, xyz[:, :2])
    assert torch.allclose(w.sum(-1), torch.ones(1, 4))
    known = xyz[:, [0, 2, 3]]  # x = 0, 1, 0.5
    idx, w = three_nn(xyz, known)
    assert idx[0, 1].tolist() == [0, 2, 1], "0.1 is nearest 0, then 0.5, then 1"
    d = torch.tensor([0.1, 0.4, 0.9])
    assert torch.allclose(w[0, 1], (1 / d) / (1 / d).sum(), atol=1e-5), "inverse-distance weights"
    assert split_sizes(512, (768, 256)) == [384, 128] and sum(split_sizes(7, (5, 3))) == 7


def test_prefix_geometry_keeps_centroids_per_part():
    xyz = torch.rand(1, 256, 3)
    geo = compute_geometry(xyz, CFG.sa, (192, 64))
    fps1 = geo["fps1"][0]
    assert fps1.numel() == 64 and (fps1 < 192).sum() == 48, "centroids shared 3:1 like the parts"
    with pytest.raises(ValueError, match="do not add up"):
        compute_geometry(xyz, CFG.sa, (100, 100))


def test_batchnorm_fusion_preserves_outputs():
    torch.manual_seed(3)
    m = A3DModel(CFG)
    m.train()
    x = fake_batch(b=4)
    for _ in range(3):  # non-trivial running statistics
        m.scoring.scene(x)
    m.eval()
    before = m.scoring.scene(x).F
    fuse_batchnorm(m)
    assert torch.allclose(before, m.scoring.scene(x).F, atol=1e-4)
    assert not any(isinstance(mod, torch.nn.BatchNorm1d) for mod in m.modules())


def test_config_validation_names_the_bad_value():
    with pytest.raises(ConfigError, match="task 'screwing'"):
        A3DConfig(task="screwing")
    with pytest.raises(ConfigError, match="aff_topk"):
        A3DConfig(aff_topk=60, aff_directions=50)
    with pytest.raises(ConfigError, match="unknown A3D config key"):
        A3DConfig.from_dict({"n_pints": 3})
    c = A3DConfig(n_points=512)
    assert A3DConfig.from_dict(c.to_dict()) == c


def test_point_motion_is_each_points_rigid_displacement():
    from a3d_bench.models.networks import point_motion

    cfg = A3DConfig()
    xyz = torch.tensor([[[0.1, 0.0, 0.0], [0.0, 0.1, 0.0]]])  # (1, 2, 3), centred on the base centroid
    feats = torch.tensor([[[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]]])  # +2 cm along x and +5 deg about z
    v = point_motion(xyz, feats, cfg)[0, :, 0]
    turn = float(0.1 * np.radians(5.0) / 0.02)  # the turn's displacement at 10 cm, in thresholds
    assert torch.allclose(v, torch.tensor([[1.0, turn, 0.0], [1.0 - turn, 0.0, 0.0]]), atol=1e-5)
    # the point at +x goes +y when the base turns +z and -y when it turns -z: the field is odd in the turn
    assert torch.allclose(point_motion(xyz, -feats, cfg), -point_motion(xyz, feats, cfg))
    far = point_motion(torch.tensor([[[5.0, 0.0, 0.0]]]), feats, cfg)
    assert float(far.abs().max()) == cfg.displacement_clip


def test_motion_field_sees_only_real_entries_and_the_direction_of_the_motion(model):
    assert model.scoring.field is not None and CFG.motion_field_dim > 0
    idx = torch.arange(10).expand(3, -1)
    x = fake_batch()
    x["ctx_mask"][:] = False
    y = {**x, "ctx_m": torch.randn_like(x["ctx_m"]) * 10}
    cx = model.scoring.point_condition(model.scoring.scene(x), idx)
    assert torch.equal(cx, model.scoring.point_condition(model.scoring.scene(y), idx))
    assert torch.count_nonzero(cx[..., -CFG.motion_field_dim:]) == 0  # no real entry: no field
    x = fake_batch()
    rev = {**x, "ctx_m": -x["ctx_m"]}
    a = model.scoring.point_condition(model.scoring.scene(x), idx)[..., -CFG.motion_field_dim:]
    b = model.scoring.point_condition(model.scoring.scene(rev), idx)[..., -CFG.motion_field_dim:]
    assert not torch.allclose(a, b), "the base moving the other way must read differently at a point"


def test_motion_field_config_and_checkpoints_from_before_it():
    from a3d_bench.models.checkpoint import upgraded_model_config

    with pytest.raises(ConfigError, match="motion_field_dim=32 needs displacement='motion'"):
        A3DConfig(displacement="raw_m")
    with pytest.raises(ConfigError, match="motion_field_dim must be >= 0"):
        A3DConfig(motion_field_dim=-1)
    old = A3DConfig(motion_field_dim=0).to_dict()
    del old["motion_field_dim"]  # a checkpoint saved before the key existed
    assert A3DConfig.from_dict(upgraded_model_config(old)).motion_field_dim == 0
    assert A3DModel(A3DConfig.from_dict(upgraded_model_config(old))).scoring.field is None
