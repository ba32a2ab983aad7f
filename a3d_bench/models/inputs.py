"""Model inputs from dataset rows or from a live observation: one conversion for both.

Observation clouds are in farthest-point order per part (a prefix of a part is its
farthest-point sample; tasks/observation.py), so sub-sampling a part is taking a prefix and
the backbone's centroids are nested prefixes too: no farthest-point loop runs at all. Pass
`fps_ordered=False` for clouds in any other order (batched FPS then).

A model input holds the sub-sampled cloud of the base (first `n_base` points) and the operated
part, centred on the base's centroid, with channels [x, y, z, nx, ny, nz, is_base]; p_op; the
indices of the points nearest to p_op, p_sp and each context support; the support direction;
the context (support index, direction, displacement features) with its mask; and the backbone geometry
(pointnet2.compute_geometry). Everything here depends on geometry only, so a dataset is
converted once (`prepare_rows`) and training steps only index into tensors.

With `cfg.frame == "operation"` every vector is expressed in the operation frame
(operation_frame.py: z up, x the tool's motion axis or the centroid -> p_op direction): the frame is a
turn about z through the centroid, so the nearest-point indices and the backbone geometry are those
of the world-frame cloud; `frame_yaw` (B,) maps outputs back (`to_world_points`, `to_world_directions`).
"""
from __future__ import annotations

import numpy as np
import torch

from .config import DISPLACEMENTS, A3DConfig
from ..operation_frame import HORIZONTAL_MOTION_TASKS, operation_yaw, yaw_rotations
from ..point_sampling import farthest_point_sample
from .pointnet2 import compute_geometry, gather

IN_FEATURES = 4  # normal (3) + is_base (1); xyz is the position channel


def _subsample(pts: torch.Tensor, n: int, fps_ordered: bool) -> torch.Tensor:
    """(B, M, 6) -> (B, n, 6) farthest-point subsample (repeats points when M < n)."""
    if fps_ordered and n <= pts.shape[1]:
        return pts[:, :n]
    return gather(pts, farthest_point_sample(pts[..., :3].contiguous(), n))


def _nearest(cloud_xyz: torch.Tensor, q: torch.Tensor, valid: torch.Tensor | None = None) -> torch.Tensor:
    """cloud (B, N, 3), queries (B, Q, 3) -> (B, Q) index of the nearest (valid) cloud point."""
    d = torch.cdist(q, cloud_xyz)
    if valid is not None:
        d = d.masked_fill(~valid.unsqueeze(1), float("inf"))
    return d.argmin(-1)


def displacement_features(cfg: A3DConfig, m, motion) -> torch.Tensor:
    """The context encoder's displacement input for attempts with raw m (..., 12) and world-frame
    motion (..., 6): `motion` -> [translation / translation_scale, rotation vector / rotation_scale]
    clipped to +-displacement_clip, so that a displacement at the threshold reads 1 whatever the units
    and the vector turns with the clouds (both world frame); `raw_m` -> m as stored."""
    if cfg.displacement == "raw_m":
        return torch.tensor(np.asarray(m), dtype=torch.float32)  # a copy: the input may be a read-only view
    mo = torch.tensor(np.asarray(motion), dtype=torch.float32)
    scale = torch.tensor([cfg.translation_scale] * 3 + [np.radians(cfg.rotation_scale)] * 3, dtype=torch.float32)
    return (mo / scale).clamp(-cfg.displacement_clip, cfg.displacement_clip)


def still_displacement(cfg: A3DConfig, shape: tuple[int, ...]) -> torch.Tensor:
    """The displacement features (shape + (displacement_dim,)) of attempts in which the base did not
    move: the identity m for `raw_m`, zeros for `motion`. What "no motion seen" reads as for a model."""
    eye = np.broadcast_to(np.eye(4)[:3].reshape(12), shape + (12,))
    return displacement_features(cfg, eye, np.zeros(shape + (6,)))


@torch.no_grad()
def build_inputs(points: np.ndarray, n_parts: np.ndarray, p_op: np.ndarray, cfg: A3DConfig,
                 support_point: np.ndarray | None = None, support_direction: np.ndarray | None = None,
                 ctx_point: np.ndarray | None = None, ctx_direction: np.ndarray | None = None,
                 ctx_m: np.ndarray | None = None, ctx_mask: np.ndarray | None = None,
                 ctx_motion: np.ndarray | None = None, fps_ordered: bool = True,
                 tool_grasp: np.ndarray | None = None, scale: np.ndarray | None = None) -> dict[str, torch.Tensor]:
    """Batched conversion. points (B, 2, M, 6) [part 0 base, part 1 operated or zeros], n_parts (B,),
    p_op (B, 3); optional support (B, 3) x2; context (B, H, 3) x2, m (B, H, 12), mask (B, H),
    motion (B, H, 6) (needed when cfg.displacement is "motion"); tool_grasp (B, 7) (needed for the
    operation frame of push and pull, whose x axis is the tool's motion axis). All world frame.
    `scale` (B,), if given, multiplies every position about the base centroid (the cloud, p_op, the
    supports, the context's translations; not normals or directions): the shown height of
    `observation_scale` (out["scale"]; to_world_points divides it out)."""
    pts = torch.as_tensor(np.asarray(points), dtype=torch.float32)
    b = pts.shape[0]
    cloud, is_base, two = _joint_cloud(pts, np.asarray(n_parts), cfg, fps_ordered)
    # centre on the base centroid: a translation of the whole scene changes nothing
    center = (cloud[..., :3] * is_base.unsqueeze(-1)).sum(1) / is_base.sum(1, keepdim=True)
    cloud[..., :3] -= center.unsqueeze(1)
    yaw = frame_yaw(cfg, p_op, tool_grasp, center.numpy())
    rot = yaw_rotations(yaw)  # (B, 3, 3) frame -> world; every world vector v enters as rot^T v
    frame = torch.as_tensor(rot, dtype=torch.float32)

    def in_frame(v) -> torch.Tensor:
        v = torch.as_tensor(np.asarray(v), dtype=torch.float32)
        return torch.einsum("bji,bnj->bni", frame, v.reshape(b, -1, 3)).reshape(v.shape) if cfg.frame != "world" else v

    shown = torch.ones(b) if scale is None else torch.as_tensor(np.asarray(scale), dtype=torch.float32).reshape(b)

    def position(v, n: int) -> torch.Tensor:  # world points (B, n, 3) -> the model's: centred, scaled, turned
        v = torch.as_tensor(np.asarray(v), dtype=torch.float32).reshape(b, n, 3)
        return in_frame(shown[:, None, None] * (v - center.unsqueeze(1)))

    cloud[..., :3] *= shown[:, None, None]
    cloud[..., :3], cloud[..., 3:6] = in_frame(cloud[..., :3]), in_frame(cloud[..., 3:6])
    out = {"points": cloud, "center": center, "is_base": is_base, "frame_yaw": torch.as_tensor(yaw, dtype=torch.float32)}
    if scale is not None:
        out["scale"] = shown
    p_op_c = position(p_op, 1)
    out["p_op"] = p_op_c[:, 0]
    out["op_idx"] = _nearest(cloud[..., :3], p_op_c)[:, 0]
    if support_point is not None:
        sp = position(support_point, 1)
        out["sp_idx"] = _nearest(cloud[..., :3], sp, is_base)[:, 0]
        out["direction"] = in_frame(np.asarray(support_direction, dtype=np.float32).reshape(b, 3))
    out.update(_context_inputs(cfg, cloud, is_base, position, in_frame, shown, ctx_point, ctx_direction, ctx_m,
                               ctx_mask, ctx_motion))
    out.update(_backbone_geometry(cloud[..., :3].contiguous(), two, cfg, fps_ordered))
    return out


def _joint_cloud(pts: torch.Tensor, n_parts: np.ndarray, cfg: A3DConfig, fps_ordered: bool):
    """(cloud (B, N, 7): xyz, normal, is-base flag; is_base (B, N); two (B,): two-part samples): the
    base's n_base points then the operated part's, or the base alone where there is one part."""
    b = pts.shape[0]
    two = torch.as_tensor(n_parts).long().reshape(b) >= 2
    n, nb = cfg.n_points, cfg.n_base
    cloud = torch.zeros(b, n, 7)
    is_base = torch.zeros(b, n, dtype=torch.bool)
    if two.any():
        base = _subsample(pts[two, 0], nb, fps_ordered)
        op = _subsample(pts[two, 1], n - nb, fps_ordered)
        cloud[two, :, :6] = torch.cat([base, op], 1)
        is_base[two, :nb] = True
    if (~two).any():
        cloud[~two, :, :6] = _subsample(pts[~two, 0], n, fps_ordered)
        is_base[~two] = True
    cloud[..., 6] = is_base.float()
    return cloud, is_base, two


def _context_inputs(cfg: A3DConfig, cloud, is_base, position, in_frame, shown, ctx_point, ctx_direction, ctx_m,
                    ctx_mask, ctx_motion) -> dict:
    """The interaction context (horizon - 1 earlier attempts) in the model's frame: the nearest base
    point of each support, its direction, its displacement features and the mask; zeros without one."""
    b, h = cloud.shape[0], cfg.horizon - 1
    if ctx_point is None or h == 0:
        return {"ctx_idx": torch.zeros(b, h, dtype=torch.long), "ctx_direction": torch.zeros(b, h, 3),
                "ctx_m": torch.zeros(b, h, DISPLACEMENTS[cfg.displacement]),
                "ctx_mask": torch.zeros(b, h, dtype=torch.bool)}
    if cfg.displacement == "motion" and ctx_motion is None:
        raise ValueError("the model's context input is the world-frame motion (displacement='motion') but no "
                         "ctx_motion was given")
    motion = None
    if ctx_motion is not None:  # translation and rotation vector: both turn as vectors
        motion = np.asarray(ctx_motion, dtype=np.float32).reshape(b, h, 2, 3).copy()
        motion[:, :, 0] *= shown.numpy()[:, None, None]  # a translation scales, a rotation does not
        motion = in_frame(motion).reshape(b, h, 6).numpy()
    return {"ctx_idx": _nearest(cloud[..., :3], position(ctx_point, h), is_base),
            "ctx_direction": in_frame(np.asarray(ctx_direction, dtype=np.float32).reshape(b, h, 3)),
            "ctx_m": displacement_features(cfg, np.asarray(ctx_m).reshape(b, h, 12), motion),
            "ctx_mask": torch.as_tensor(np.asarray(ctx_mask)).bool().reshape(b, h)}


def _backbone_geometry(xyz: torch.Tensor, two: torch.Tensor, cfg: A3DConfig, fps_ordered: bool) -> dict:
    """PointNet++'s centroids, neighbours and interpolation (compute_geometry) of the whole batch, or
    per group where one- and two-part samples are mixed (their prefixes differ)."""
    b, n, nb = xyz.shape[0], cfg.n_points, cfg.n_base
    if bool(two.all()) or bool((~two).all()):
        sizes = (nb, n - nb) if bool(two.all()) else (n,)
        return compute_geometry(xyz, cfg.sa, sizes if fps_ordered else None)
    geos = [(mask, compute_geometry(xyz[mask], cfg.sa, sizes if fps_ordered else None))
            for mask, sizes in ((two, (nb, n - nb)), (~two, (n,)))]
    out = {}
    for name, v in geos[0][1].items():
        full = torch.zeros((b,) + v.shape[1:], dtype=v.dtype)
        for mask, g in geos:
            full[mask] = g[name]
        out[name] = full
    return out


def frame_yaw(cfg: A3DConfig, p_op, tool_grasp, center: np.ndarray) -> np.ndarray:
    """(B,) the yaw of the model's input frame: operation_frame.operation_yaw, or 0 (world axes)."""
    b = len(center)
    if cfg.frame == "world":
        return np.zeros(b)
    if tool_grasp is None:
        if cfg.task in HORIZONTAL_MOTION_TASKS:
            raise ValueError(f"the {cfg.task} model's inputs are in the operation frame, whose x axis is the tool's "
                             f"motion axis: pass tool_grasp (the observation's / dataset's tool grasp pose)")
        tool_grasp = np.tile([0.0, 0, 0, 1, 0, 0, 0], (b, 1))  # unused: the frame follows p_op on this task
    return operation_yaw(cfg.task, np.asarray(p_op, dtype=np.float64).reshape(b, 3), tool_grasp, center)


def to_world_points(x: dict[str, torch.Tensor], pts: torch.Tensor, row: int = 0) -> torch.Tensor:
    """Points (..., 3) of row `row` of a model input, in its frame -> world coordinates."""
    k = x["scale"][row] if "scale" in x else 1.0
    return to_world_directions(x, pts, row) / k + x["center"][row]


def to_world_directions(x: dict[str, torch.Tensor], d: torch.Tensor, row: int = 0) -> torch.Tensor:
    """Directions (..., 3) of row `row` of a model input, in its frame -> world."""
    rot = torch.as_tensor(yaw_rotations(x["frame_yaw"][row: row + 1].double().numpy())[0], dtype=d.dtype)
    return d @ rot.T


def index_inputs(inputs: dict[str, torch.Tensor], idx) -> dict[str, torch.Tensor]:
    """Rows `idx` of a prepared batch (all tensors share the leading batch axis)."""
    return {k: v[idx] for k, v in inputs.items()}


def scale_about_height(base_points: np.ndarray, height: float) -> float:
    """The factor that makes the base cloud `height` m tall (its z extent): the shown height of item 4
    of the operation-frame issue (docs/design.md, "Push and pull bases are shown at the training
    drawers' height")."""
    z = np.asarray(base_points)[:, 2]
    return float(height / max(float(z.max() - z.min()), 1e-3))


def observation_scale(base_points: np.ndarray, height: float) -> np.ndarray | None:
    """The (1,) scale that shows an observation's base `height` m tall, or None where height is 0 (as
    observed): the `scale` argument of build_inputs and models/dp3.policy_inputs."""
    return np.array([scale_about_height(base_points, height)]) if height > 0 else None


def observation_inputs(obs, context, cfg: A3DConfig, scale_to: float = 0.0) -> dict[str, torch.Tensor]:
    """A batch of one from a live Observation and its interaction context (ContextEntry list,
    oldest first): the last horizon - 1 entries, masked where the attempt had no support action.
    `scale_to` > 0: positions scaled so the base is that tall (scale_about_height); 0: as observed."""
    m_parts = obs.points.shape[1]
    pts = np.zeros((1, 2, m_parts, 6), np.float32)
    pts[0, : len(obs.points)] = obs.points[:2]
    h = cfg.horizon - 1
    cp, cd = np.zeros((1, h, 3), np.float32), np.zeros((1, h, 3), np.float32)
    cm, mask = np.zeros((1, h, 12), np.float32), np.zeros((1, h), bool)
    cmo = np.zeros((1, h, 6), np.float32)
    recent = list(context)[-h:] if h else []
    for j, c in enumerate(recent):
        if c.action is not None:
            cp[0, j], cd[0, j] = c.action.point, c.action.direction
            cm[0, j] = np.asarray(c.m, dtype=np.float32).reshape(12)
            if c.motion is None and cfg.displacement == "motion":
                raise ValueError("a context entry without its world-frame motion: the model needs it "
                                 "(displacement='motion'); the protocol records it for every attempt")
            cmo[0, j] = 0.0 if c.motion is None else np.asarray(c.motion, dtype=np.float32).reshape(6)
            mask[0, j] = True
    return build_inputs(pts, np.array([len(obs.points)]), np.asarray(obs.p_op)[None], cfg,
                        ctx_point=cp, ctx_direction=cd, ctx_m=cm, ctx_mask=mask, ctx_motion=cmo,
                        tool_grasp=np.asarray(obs.tool_grasp)[None],
                        scale=observation_scale(obs.base_points, scale_to))
