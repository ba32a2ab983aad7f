"""The operation frame (operation_frame.py) that A3D's and DP3's inputs live in: its axes from the
observation alone, the whole scene turned about gravity turns the decision with it, flipping the
tool's axis (same clouds) changes the support, a checkpoint from before the frame keeps the world
frame, and the face sampler lands on the face the operation loads."""
from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from a3d_bench.geometry import mat_to_quat, quat_to_mat
from a3d_bench.methods import make_method
from a3d_bench.methods.a3d import A3DSupport
from a3d_bench.models.config import A3DConfig
from a3d_bench.models.dp3 import DP3Config, action_to_frame, action_to_world, policy_inputs
from a3d_bench.models.inputs import observation_inputs
from a3d_bench.models.networks import A3DModel
from a3d_bench.operation_frame import from_frame, operation_yaw, to_frame, tool_motion_axes
from a3d_bench.tasks.observation import Observation
from sizes import SMALL_A3D


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _turned(obs: Observation, a: float) -> Observation:
    """The whole scene turned by `a` about the world's z (clouds, normals, p_op, the tool's poses)."""
    r = _rz(a)
    pts = obs.points.astype(np.float64).copy()
    pts[..., :3] = pts[..., :3] @ r.T
    pts[..., 3:6] = pts[..., 3:6] @ r.T

    def pose(p):
        return np.concatenate([r @ p[:3], mat_to_quat(r @ quat_to_mat(p[3:]))])
    return Observation(pts, r @ obs.p_op, pose(obs.tool_state), pose(obs.tool_grasp), obs.part_names, obs.task)


def _flipped_tool(obs: Observation) -> Observation:
    """The same clouds and p_op, the tool's grasp turned 180 deg about z: its motion axis reversed."""
    g = obs.tool_grasp.copy()
    g[3:] = mat_to_quat(_rz(math.pi) @ quat_to_mat(g[3:]))
    return Observation(obs.points, obs.p_op, obs.tool_state, g, obs.part_names, obs.task)


def _observe(task: str, seed: int) -> Observation:
    """The first observation of episode `seed` of `task` (train split), from real rendering."""
    from a3d_bench.eval.runner import make_env

    env = make_env(task, "train")
    try:
        obs, _ = env.reset(seed=seed)
    finally:
        env.close()
    return obs


@pytest.fixture(scope="module")
def push_obs():
    return _observe("push", 5)


def _method(task: str) -> A3DSupport:
    """A3D with a freshly initialised small network in the operation frame (no checkpoint needed:
    what is tested is where its inputs and outputs live, not what it learned)."""
    torch.manual_seed(0)
    model = A3DModel(A3DConfig.from_dict({**SMALL_A3D, "task": task})).eval()
    return A3DSupport.from_model(model, seed=0, start_check=False)


def test_frame_axes_follow_the_tool_and_p_op():
    grasp = np.array([[0.3, 0.1, 0.2, *mat_to_quat(np.array([[0, 0, -1.0], [0, 1.0, 0], [1.0, 0, 0]]))]])
    # the TCP's z axis of that pose is the world's -x: push moves along it, pull back out along +x
    assert np.allclose(tool_motion_axes("push", grasp)[0], [-1, 0, 0], atol=1e-9)
    assert np.allclose(tool_motion_axes("pull", grasp)[0], [1, 0, 0], atol=1e-9)
    c = np.zeros((1, 3))
    assert np.isclose(abs(operation_yaw("push", np.array([[0.0, 0.5, 0.0]]), grasp, c)[0]), math.pi)
    assert np.isclose(operation_yaw("pull", np.array([[0.0, 0.5, 0.0]]), grasp, c)[0], 0.0)
    # screw and pick-up: the horizontal direction from the centroid to p_op, whatever the tool's axis
    for task in ("screw", "pickup"):
        assert np.isclose(operation_yaw(task, np.array([[0.0, 0.5, 0.9]]), grasp, c)[0], math.pi / 2)
    v = np.random.default_rng(0).normal(size=(4, 5, 3))
    yaw = np.array([0.3, -2.0, 1.0, 3.1])
    assert np.allclose(from_frame(to_frame(v, yaw), yaw), v)
    assert np.allclose(to_frame(v, yaw)[..., 2], v[..., 2])  # z is up in both


@pytest.mark.parametrize("angle", [0.7, -2.2])
def test_turning_the_scene_about_gravity_turns_the_decision(push_obs, angle):
    x0 = observation_inputs(push_obs, [], _method("push").model.cfg)
    x1 = observation_inputs(_turned(push_obs, angle), [], _method("push").model.cfg)
    # the model's inputs do not change at all (up to float error): the frame turned with the scene
    assert torch.allclose(x0["points"], x1["points"], atol=1e-5)
    assert torch.allclose(x0["p_op"], x1["p_op"], atol=1e-5)
    d0 = _method("push").act(push_obs, []).action
    d1 = _method("push").act(_turned(push_obs, angle), []).action
    np.testing.assert_allclose(d1.point, _rz(angle) @ d0.point, atol=1e-4)
    np.testing.assert_allclose(d1.direction, _rz(angle) @ d0.direction, atol=1e-4)


def _scaled(obs: Observation, k: float) -> Observation:
    """The whole scene scaled by `k` about the base cloud's centroid (clouds, p_op, the tool's positions)."""
    c = obs.base_points[:, :3].astype(np.float64).mean(0)
    pts = obs.points.astype(np.float64).copy()
    pts[..., :3] = c + k * (pts[..., :3] - c)

    def pose(p):
        return np.concatenate([c + k * (p[:3] - c), p[3:]])
    return Observation(pts, c + k * (obs.p_op - c), pose(obs.tool_state), pose(obs.tool_grasp), obs.part_names, obs.task)


def test_the_scale_probe_shows_every_base_at_one_height(push_obs):
    """scale_to: a scene twice as large gives the same model inputs and the same decision, scaled;
    off (0), the inputs are as observed and the method's config is as before."""
    big = _scaled(push_obs, 2.0)
    cfg = _method("push").model.cfg
    x0, x1 = observation_inputs(push_obs, [], cfg, scale_to=0.2), observation_inputs(big, [], cfg, scale_to=0.2)
    assert torch.allclose(x0["points"], x1["points"], atol=1e-5) and torch.allclose(x0["p_op"], x1["p_op"], atol=1e-5)
    z = x0["points"][0, x0["is_base"][0], 2]
    assert abs(float(z.max() - z.min()) - 0.2) < 0.02  # the model's base (a subsample) is ~0.2 m tall
    assert not torch.allclose(observation_inputs(big, [], cfg)["points"], x1["points"], atol=1e-3)  # off: as seen

    def method(**kw):
        m = _method("push")
        m.scale_to = kw.get("scale_to", 0.0)
        return m
    c = push_obs.base_points[:, :3].astype(np.float64).mean(0)
    a0, a1 = method(scale_to=0.2).act(push_obs, []).action, method(scale_to=0.2).act(big, []).action
    np.testing.assert_allclose(a1.point, c + 2.0 * (a0.point - c), atol=1e-4)
    np.testing.assert_allclose(a1.direction, a0.direction, atol=1e-4)
    assert "scale_to" not in method().config() and method(scale_to=0.2).config()["scale_to"] == 0.2


def test_push_and_pull_bases_are_shown_at_the_training_drawers_median_height():
    """TRAINING_BASE_HEIGHT is the median height of the train split's base meshes (catalog), the
    shipped A3D rows use it on push / pull only, and the world-frame row shows bases as observed."""
    import trimesh

    from a3d_bench.methods.a3d import TRAINING_BASE_HEIGHT
    from a3d_bench.parts.catalog import Catalog

    cat = Catalog.load()
    for task, height in TRAINING_BASE_HEIGHT.items():
        z = [np.ptp(trimesh.load(cat.mesh_path(a.base_part), force="mesh").bounds[:, 2])
             for a in cat.split_assemblies(task, "train")]
        assert abs(float(np.median(z)) - height) < 0.02, (task, np.median(z))  # catalog 2.0: 0.218 m
    for name in ("a3d", "a3d-no-adapt", "a3d-no-topk"):
        m = make_method(name)
        assert m.shown_height("pull") == 0.2 and m.shown_height("screw") == 0.0
        assert make_method(name, scale_to=0).shown_height("pull") == 0.0  # off when asked


@pytest.mark.parametrize("name", ["a3d", "dp3"])
def test_a_shown_height_beyond_two_metres_is_refused_naming_the_range(name):
    from a3d_bench.methods.registry import MethodArgumentError, check_method_args

    check_method_args(name, {"scale_to": 0.35})
    with pytest.raises(MethodArgumentError, match=r"argument 'scale_to' must be in \[0.0, 2.0\], got 20"):
        check_method_args(name, {"scale_to": 20})


def test_the_world_frame_model_does_not_turn_with_the_scene(push_obs):
    cfg = A3DConfig.from_dict({**SMALL_A3D, "task": "push", "frame": "world"})
    x0, x1 = observation_inputs(push_obs, [], cfg), observation_inputs(_turned(push_obs, 1.0), [], cfg)
    assert not torch.allclose(x0["points"], x1["points"], atol=1e-3)  # the negative control


def test_flipping_the_tools_axis_changes_the_support(push_obs):
    flipped = _flipped_tool(push_obs)
    x0 = observation_inputs(push_obs, [], _method("push").model.cfg)
    x1 = observation_inputs(flipped, [], _method("push").model.cfg)
    assert abs(abs(float(x1["frame_yaw"] - x0["frame_yaw"])) - math.pi) < 1e-5  # the frame turned half a turn
    a0, a1 = _method("push").act(push_obs, []).action, _method("push").act(flipped, []).action
    assert np.linalg.norm(a0.point - a1.point) > 1e-3 or np.linalg.norm(a0.direction - a1.direction) > 1e-3


def test_the_heads_see_the_point_relative_to_p_op(push_obs):
    """Moving p_op alone (same clouds, same frame yaw) changes the critic's score through E_rel."""
    m = _method("screw")
    obs = Observation(push_obs.points, push_obs.p_op, push_obs.tool_state, push_obs.tool_grasp,
                      push_obs.part_names, "screw")
    x = observation_inputs(obs, [], m.model.cfg)
    s = m.model.scoring.scene(x)
    idx = torch.arange(16)[None]
    dirs = torch.tensor([[0.0, 0.0, 1.0]]).expand(1, 16, 3)
    before = m.model.scoring.score(s, idx, dirs)
    s.p_op = s.p_op + torch.tensor([[0.0, 0.0, 0.2]])  # up: the frame's yaw does not depend on z
    assert not torch.allclose(before, m.model.scoring.score(s, idx, dirs))
    off = A3DModel(A3DConfig.from_dict({**SMALL_A3D, "op_relative": False}))
    assert off.scoring.enc_rel is None
    assert off.scoring.head[0].in_features == m.model.scoring.head[0].in_features - SMALL_A3D["point_dim"]


def test_a_checkpoint_from_before_the_frame_keeps_the_world_frame():
    """A stored model config that names no frame (the checkpoints of benchmark 0.3 before the
    operation frame) reads as the world frame without E_rel, as it was trained."""
    from a3d_bench.models.checkpoint import upgraded_model_config

    now = A3DConfig.from_dict({**SMALL_A3D, "task": "push"}).to_dict()
    assert now["frame"] == "operation" and now["op_relative"] is True
    old = {k: v for k, v in now.items() if k not in ("frame", "op_relative")}
    cfg = A3DConfig.from_dict(upgraded_model_config(old))
    assert cfg.frame == "world" and cfg.op_relative is False


def test_dp3_inputs_turn_with_the_scene(push_obs):
    cfg = DP3Config("push", n_points=128)
    turned = _turned(push_obs, 1.3)
    outs = []
    for o in (push_obs, turned):
        xyz, state, frame = policy_inputs(cfg, o.base_points[None, :128, :3], o.p_op[None], o.tool_grasp[None])
        outs.append((xyz, state, frame))
    assert torch.allclose(outs[0][0], outs[1][0], atol=1e-5)
    assert torch.allclose(outs[0][1], outs[1][1], atol=1e-5)
    assert outs[0][1].shape == (1, cfg.state_inputs) == (1, 12)
    # an action round-trips through the frame, and one action means the turned support in the turned scene
    p, d = push_obs.base_points[None, 7, :3].astype(np.float64), np.array([[0.0, 0.6, 0.8]])
    a = action_to_frame(cfg, p, d, outs[0][2])
    p_back, d_back = action_to_world(cfg, a, outs[0][2])
    np.testing.assert_allclose(p_back, p, atol=1e-6)
    np.testing.assert_allclose(d_back, d, atol=1e-9)
    p_t, d_t = action_to_world(cfg, a, outs[1][2])
    np.testing.assert_allclose(p_t[0], _rz(1.3) @ p[0], atol=1e-5)
    np.testing.assert_allclose(d_t[0], _rz(1.3) @ d[0], atol=1e-6)


def test_dp3_inputs_at_a_shown_height_do_not_see_the_scenes_size(push_obs):
    """DP3's policy inputs with the shown height: a scene twice as large gives the same inputs, and
    one action maps back to the support scaled with the scene."""
    from a3d_bench.models.inputs import scale_about_height

    cfg = DP3Config("push", n_points=128)
    outs = []
    for o in (push_obs, _scaled(push_obs, 2.0)):
        k = np.array([scale_about_height(o.base_points, 0.2)])
        outs.append(policy_inputs(cfg, o.base_points[None, :128, :3].astype(np.float64), o.p_op[None],
                                  o.tool_grasp[None], k))
    assert torch.allclose(outs[0][0], outs[1][0], atol=1e-5) and torch.allclose(outs[0][1], outs[1][1], atol=1e-5)
    c = push_obs.base_points[:, :3].astype(np.float64).mean(0)  # the centre _scaled scales about
    p, d = push_obs.base_points[None, 7, :3].astype(np.float64), np.array([[0.0, 0.6, 0.8]])
    a = action_to_frame(cfg, p, d, outs[0][2])
    np.testing.assert_allclose(action_to_world(cfg, a, outs[0][2])[0], p, atol=1e-6)
    p2, d2 = action_to_world(cfg, a, outs[1][2])
    np.testing.assert_allclose(p2[0], c + 2.0 * (p[0] - c), atol=1e-5)
    np.testing.assert_allclose(d2, d, atol=1e-9)
    assert make_method("dp3").shown_height("push") == 0.0  # DP3 shows bases as observed by default
    assert make_method("dp3", scale_to=0.2).shown_height("push") == 0.2


@pytest.mark.parametrize("task", ["push", "pull"])
def test_face_sampler_spreads_over_the_face_the_tool_drags_toward(task):
    obs = _observe(task, 11)
    f = tool_motion_axes(task, obs.tool_grasp[None])[0]
    f[2] = 0.0
    f /= np.linalg.norm(f)
    sampler = make_method("face", seed=0)
    pts = obs.base_points[:, :3]
    chosen = []
    for ep in range(40):
        sampler.reset(ep)
        a = sampler.act(obs, []).action
        i = int(np.argmin(np.linalg.norm(pts - a.point, axis=1)))
        assert obs.base_points[i, 3:6] @ f >= 0.7  # on the loaded face
        assert a.direction @ f > 0.4 and a.direction[2] >= 0  # from its outside, never from below
        chosen.append(a.point)
    chosen = np.array(chosen)
    face = pts[obs.base_points[:, 3:6] @ f >= 0.7]
    # spread over the face: heights across most of its span, not one spot (the heuristic's)
    assert np.ptp(chosen[:, 2]) > 0.5 * np.ptp(face[:, 2])


def test_face_sampler_grasps_all_around_the_rim():
    obs = _observe("pickup", 4)
    sampler = make_method("face", seed=0)
    c = obs.base_points[:, :3].mean(0)
    tool_side = (obs.p_op - c)[:2] / np.linalg.norm((obs.p_op - c)[:2])
    sides = []
    for ep in range(40):
        sampler.reset(ep)
        p = sampler.act(obs, []).action.point
        r = (p - c)[:2]
        sides.append(float(r @ tool_side / np.linalg.norm(r)))
    assert min(sides) < -0.5 and max(sides) > 0.5  # far side and near side of the tool's grasp


def test_hybrid_with_the_face_weight_draws_from_it_and_checks_the_weights():
    h = make_method("hybrid", seed=0, random_weight=0.2, side_weight=0.2, face_weight=0.6)
    assert h.config()["face_weight"] == 0.6
    with pytest.raises(ValueError, match=r"face_weight must be in \[0, 1 - random_weight - side_weight\]"):
        make_method("hybrid", seed=0, random_weight=0.5, side_weight=0.25, face_weight=0.5)
    assert "face_weight" not in make_method("hybrid", seed=0).config()  # older datasets' identity unchanged


def test_face_sampler_top_band_adds_blocks_on_the_top_behind_the_edge_and_zero_keeps_the_old_draws():
    obs = _observe("pull", 11)
    f = tool_motion_axes("pull", obs.tool_grasp[None])[0]
    f[2] = 0.0
    f /= np.linalg.norm(f)
    pts, nrm = obs.base_points[:, :3].astype(np.float64), obs.base_points[:, 3:6]
    depth = (pts - pts.mean(0)) @ f
    depth /= depth.max()

    def draws(sampler, n=60):
        out = []
        for ep in range(n):
            sampler.reset(ep)
            out.append(sampler.act(obs, []).action)
        return out

    old = draws(make_method("face", seed=0))
    same = draws(make_method("face", seed=0, top_band=0.0))
    assert all(np.array_equal(a.point, b.point) and np.array_equal(a.direction, b.direction) for a, b in zip(old, same))
    banded = draws(make_method("face", seed=0, top_band=0.3))
    on_top = []
    for a in banded:
        i = int(np.argmin(np.linalg.norm(pts - a.point, axis=1)))
        if nrm[i, 2] >= 0.7:  # a top point: within the band, approached as a block (along +f, from above)
            assert depth[i] >= 0.7 - 1e-9, depth[i]
            assert a.direction @ f > 0.4 and a.direction[2] >= 0
            on_top.append(depth[i])
        else:
            assert nrm[i] @ f >= 0.7  # else still the loaded face
    assert len(on_top) >= 5 and min(on_top) < 0.9, on_top  # the band behind the edge is covered, not just the edge
    assert make_method("face", seed=0, top_band=0.3).config()["top_band"] == 0.3
    assert "top_band" not in make_method("face", seed=0).config()
    with pytest.raises(ValueError, match=r"argument 'top_band' must be in \[0.0, 1.0\], got 1.5"):
        make_method("face", seed=0, top_band=1.5)


def test_generate_config_face_top_band_is_checked_recorded_and_absent_when_zero():
    from a3d_bench.data.schema import DatasetError
    from a3d_bench.data.store import reproduce_command
    from a3d_bench.workflows.generate import GenerateConfig

    assert "face_top_band" not in GenerateConfig("pull", samples=4, random_weight=0.4, face_weight=0.2).identity()
    cfg = GenerateConfig("pull", samples=4, random_weight=0.4, face_weight=0.2, face_top_band=0.3)
    assert cfg.identity()["face_top_band"] == 0.3 and cfg.sampler_kwargs["face_top_band"] == 0.3
    assert make_method("hybrid", **cfg.sampler_kwargs).face.top_band == 0.3
    assert "--face-weight 0.2 --face-top-band 0.3 --seed 0" in reproduce_command(cfg.identity(), "4.1.0")
    with pytest.raises(DatasetError, match="give it a face_weight > 0"):
        GenerateConfig("pull", samples=4, face_top_band=0.3)
    with pytest.raises(DatasetError, match="applies to push and pull"):
        GenerateConfig("screw", samples=4, random_weight=0.4, face_weight=0.2, face_top_band=0.3)
    with pytest.raises(DatasetError, match=r"face_top_band must be in \[0, 1\]"):
        GenerateConfig("pull", samples=4, random_weight=0.4, face_weight=0.2, face_top_band=-0.1)
