"""The interaction context as A3D sees it: built the same way at training time (dataset columns,
`context_arrays`) and at inference time (`observation_inputs` from the live context), the last
horizon - 1 attempts oldest first, masked where an attempt had no support action; and the
w/o Adaptation ablation really runs without it."""
from __future__ import annotations

import numpy as np
import pytest
import torch

from a3d_bench.methods.base import ContextEntry
from a3d_bench.models.config import A3DConfig
from a3d_bench.models.inputs import build_inputs, displacement_features, observation_inputs, to_world_points
from a3d_bench.operation_frame import to_frame
from a3d_bench.models.networks import A3DModel
from a3d_bench.tasks.observation import Observation
from a3d_bench.tasks.support import make_action
from a3d_bench.training.prepared import context_arrays

CTX_KEYS = ("ctx_idx", "ctx_direction", "ctx_m", "ctx_mask")


def _episode(rng, n_attempts: int, no_support: set[int]):
    """One episode's attempts: a shared cloud (base + operated part), supports on base points; each
    attempt's displacement as (m, world-frame motion)."""
    pts = rng.normal(size=(2, 300, 6)).astype(np.float32)
    pts[..., 3:] /= np.linalg.norm(pts[..., 3:], axis=-1, keepdims=True)
    actions, ms = [], []
    for a in range(n_attempts):
        p = pts[0, rng.integers(300), :3].astype(np.float64)
        actions.append(None if a in no_support else make_action(p, rng.normal(size=3)))
        ms.append((np.eye(4)[:3] + 0.01 * rng.normal(size=(3, 4)), rng.normal(scale=0.03, size=6)))
    return pts, actions, ms


def _train_time(pts, actions, ms, row: int, cfg):
    """Context of attempt `row` as training builds it from the episode's dataset columns."""
    n = len(actions)
    has = np.array([a is not None for a in actions])
    sp = np.array([a.point if a is not None else np.zeros(3) for a in actions], np.float32)
    sd = np.array([a.direction if a is not None else np.zeros(3) for a in actions], np.float32)
    m = np.array([x.reshape(12) for x, _ in ms], np.float32)
    motion = np.array([mo for _, mo in ms], np.float32)
    cp, cd, cm, mask, cmo = context_arrays(np.zeros(n, np.int64), np.arange(n), has, sp, sd, m, cfg.horizon, motion)
    return build_inputs(pts[None], np.array([2]), np.zeros((1, 3)), cfg, ctx_point=cp[row:row + 1],
                        ctx_direction=cd[row:row + 1], ctx_m=cm[row:row + 1], ctx_mask=mask[row:row + 1],
                        ctx_motion=cmo[row:row + 1])


def _inference_time(pts, actions, ms, row: int, cfg):
    obs = Observation(pts, np.zeros(3), np.zeros(7), np.zeros(7), ("base", "op"), "screw")
    context = [ContextEntry(obs, actions[a], ms[a][0], 0.03, 6.0, "displaced", ms[a][1]) for a in range(row)]
    return observation_inputs(obs, context, cfg)


@pytest.mark.parametrize("horizon,n_attempts,no_support", [(3, 3, set()), (3, 3, {0}), (3, 5, {2}), (4, 4, {1})])
def test_training_and_inference_build_the_same_context(horizon, n_attempts, no_support):
    cfg = A3DConfig(n_points=256, horizon=horizon)
    rng = np.random.default_rng(horizon * 10 + n_attempts)
    pts, actions, ms = _episode(rng, n_attempts, no_support)
    for row in range(n_attempts):
        train, infer = _train_time(pts, actions, ms, row, cfg), _inference_time(pts, actions, ms, row, cfg)
        assert torch.equal(train["ctx_mask"], infer["ctx_mask"]), (row, train["ctx_mask"], infer["ctx_mask"])
        real = infer["ctx_mask"][0]  # masked slots may hold anything (training keeps m of a no-support
        for k in CTX_KEYS[:3]:       # attempt there); test_masked_slots_do_not_reach_the_model covers them
            assert torch.equal(train[k][0, real], infer[k][0, real]), (k, row, train[k], infer[k])
        # what the context holds: the last horizon - 1 earlier attempts, oldest first
        earlier = list(range(row))[-(horizon - 1):]
        want_mask = [a not in no_support for a in earlier] + [False] * (horizon - 1 - len(earlier))
        assert infer["ctx_mask"][0].tolist() == want_mask
        for slot, a in enumerate(earlier):
            if a not in no_support:
                m, motion = ms[a]
                # the motion as the model sees it: turned into the operation frame, then normalised
                turned = to_frame(np.asarray(motion).reshape(1, 2, 3), infer["frame_yaw"].double().numpy()).reshape(6)
                assert torch.allclose(infer["ctx_m"][0, slot], displacement_features(cfg, m.reshape(12), turned),
                                      atol=1e-6)
                base = to_world_points(infer, infer["points"][0, infer["is_base"][0], :3])
                picked = to_world_points(infer, infer["points"][0, infer["ctx_idx"][0, slot], :3])
                # the context support is the base point nearest to the real one
                d = torch.linalg.norm(base - torch.as_tensor(actions[a].point, dtype=torch.float32), dim=1)
                assert torch.linalg.norm(picked - base[d.argmin()]) < 1e-6


def _features(model, x, use_context=True):
    """The context-dependent part of the affordance network's conditioning: f_I and its attention."""
    with torch.no_grad():
        s = model.affordance.scene(x, use_context)
    return torch.cat([s.f_I.flatten(), s.attention.flatten()])


def test_masked_slots_do_not_reach_the_model():
    cfg = A3DConfig(n_points=256, top_k=4, proposals=3, aff_points=8, aff_directions=8, aff_topk=3)
    torch.manual_seed(0)
    model = A3DModel(cfg).eval()
    pts, actions, ms = _episode(np.random.default_rng(2), 3, {0})
    x = _inference_time(pts, actions, ms, 2, cfg)
    assert x["ctx_mask"][0].tolist() == [False, True]
    garbage = dict(x)
    garbage["ctx_m"], garbage["ctx_direction"] = x["ctx_m"].clone(), x["ctx_direction"].clone()
    garbage["ctx_idx"] = x["ctx_idx"].clone()
    garbage["ctx_m"][0, 0], garbage["ctx_direction"][0, 0], garbage["ctx_idx"][0, 0] = 5.0, -3.0, 17
    assert torch.allclose(_features(model, x), _features(model, garbage), atol=1e-6)


def test_without_adaptation_the_context_is_ignored_and_with_it_it_counts():
    cfg = A3DConfig(n_points=256, top_k=4, proposals=3, aff_points=8, aff_directions=8, aff_topk=3)
    torch.manual_seed(0)
    model = A3DModel(cfg).eval()
    rng = np.random.default_rng(1)
    pts, actions, ms = _episode(rng, 3, set())
    ms = [(m, rng.normal(scale=0.05, size=6)) for m, _ in ms]  # a large, informative displacement
    empty = _inference_time(pts, actions, ms, 0, cfg)
    full = _inference_time(pts, actions, ms, 2, cfg)
    assert full["ctx_mask"].all() and not empty["ctx_mask"].any()
    seen, blind, none = _features(model, full), _features(model, full, False), _features(model, empty)
    assert torch.allclose(blind, none, atol=1e-6)    # w/o Adaptation = an empty context
    assert not torch.allclose(seen, none, atol=1e-4)  # a real context changes the features


def test_still_and_reversed_displacement_features():
    """"No motion" reads as the identity m (raw_m) or zeros (motion); the motion features are odd in
    the motion (clip included), so reversing the base's motion negates them (probes/probe_a3d.py)."""
    import numpy as np

    from a3d_bench.models.config import A3DConfig
    from a3d_bench.models.inputs import still_displacement

    motion_cfg, raw_cfg = A3DConfig(displacement="motion"), A3DConfig(displacement="raw_m", motion_field_dim=0)
    assert torch.equal(still_displacement(motion_cfg, (2, 3)), torch.zeros(2, 3, 6))
    assert torch.equal(still_displacement(raw_cfg, (2,)), torch.eye(4)[:3].reshape(12).expand(2, 12))
    mo = np.array([[0.03, -0.5, 0.004, 0.1, -0.02, 0.3]], np.float32)  # one entry beyond the clip
    m = np.tile(np.eye(4)[:3].reshape(12), (1, 1))
    assert torch.allclose(displacement_features(motion_cfg, m, -mo), -displacement_features(motion_cfg, m, mo))
