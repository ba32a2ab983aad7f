"""The typed, frozen A3D model configuration, validated at construction.

Defaults follow the paper and the authors' layer table; `n_points` (points per model input, all
parts together) is the one knob scaled down from the authors' 2 x 2048 for CPU training, and the
SA centroid counts scale with it (pointnet2.level_npoints: the authors' at n_points=4096).
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields, replace

from ..errors import ConfigError, reject_unknown_keys
from ..tasks.registration import TASKS as TASK_ENV_IDS
from .pointnet2 import PAPER_FP, PAPER_SA, SALevel

TASKS = tuple(TASK_ENV_IDS)
# how an attempt's base displacement enters the context encoder (the model's E_disp input)
DISPLACEMENTS = {
    "motion": 6,   # world-frame motion (the clouds' frame): translation / translation_scale, rotvec / rotation_scale
    "raw_m": 12,   # the raw 3x4 start-frame m; how checkpoints before schema 1.2 were trained (near-inert input)
}
# where the model's inputs live (operation_frame.py; docs/design.md "The operation frame")
FRAMES = {
    "operation": "z up, x the tool's horizontal motion axis (push, pull) or the base centroid -> p_op direction "
                 "(screw, pick-up), origin the base centroid",
    "world": "the world's axes, origin the base centroid (checkpoints before the operation frame)",
}


@dataclass(frozen=True)
class A3DConfig:
    task: str = "screw"
    n_points: int = 512             # model input points (base + operated); the paper: 4096 (2 x 2048)
    base_fraction: float = 0.75     # share of n_points taken from the base part (two-part tasks)
    sa: tuple[SALevel, ...] = PAPER_SA
    fp: tuple[tuple[int, ...], ...] = PAPER_FP
    feature_dim: int = 128
    point_dim: int = 32             # point encoder 6 -> 32
    direction_dim: int = 32         # direction encoder 3 -> 32
    displacement_dim: int = 128     # displacement encoder 12 -> 128
    context_dim: int = 128
    hidden_dim: int = 128
    latent_dim: int = 128
    horizon: int = 3                # attempts per episode; context holds up to horizon - 1
    displacement: str = "motion"    # DISPLACEMENTS
    translation_scale: float = 0.02  # m; the task's displacement threshold (TaskConfig.max_translation)
    rotation_scale: float = 5.0     # deg; the task's rotation threshold (TaskConfig.max_rotation)
    displacement_clip: float = 5.0  # normalised motion clipped to +-this (a failure moves the base far)
    # per query point, what each earlier attempt's motion did there (networks.MotionField); 0 = off,
    # the paper's context (f_I only); needs displacement="motion"
    motion_field_dim: int = 32
    frame: str = "operation"        # FRAMES
    # the heads also see each query point relative to p_op (E_rel(p - p_op), in the frame), so that
    # "the far side of the tool's grasp" is a function of the point itself (docs/design.md)
    op_relative: bool = True
    kl_weight: float = 1.0          # proposal loss = (1 - cos) + kl_weight * KL (paper 1:1)
    kl_free_bits: float = 0.05      # nats per latent dim below which KL is not penalised (0 = plain KL)
    aff_points: int = 32            # affordance targets per sample per step
    aff_directions: int = 50        # proposals scored per target point
    aff_topk: int = 10              # real top-K averaged into the target
    top_k: int = 50                 # inference: points kept from the affordance map
    proposals: int = 50             # inference: cVAE samples per kept point
    argmax_proposals: int = 100     # inference, w/o Top-K: cVAE samples at the affordance argmax (paper: 100)

    def __post_init__(self):
        errs = []
        if self.task not in TASKS:
            errs.append(f"task {self.task!r} not one of {', '.join(TASKS)}")
        if self.n_points < 64:
            errs.append(f"n_points must be >= 64, got {self.n_points}")
        if not 0.1 <= self.base_fraction <= 0.95:
            errs.append(f"base_fraction must be in [0.1, 0.95], got {self.base_fraction}")
        if len(self.sa) != len(self.fp) or not self.sa:
            errs.append(f"sa and fp need the same non-zero length, got {len(self.sa)} and {len(self.fp)}")
        elif self.fp[-1][-1] != self.feature_dim:
            errs.append(f"the last fp layer must output feature_dim={self.feature_dim}, got {self.fp[-1][-1]}")
        for name in ("feature_dim", "point_dim", "direction_dim", "displacement_dim", "context_dim", "hidden_dim",
                     "latent_dim", "horizon", "aff_points", "aff_directions", "aff_topk", "top_k", "proposals",
                     "argmax_proposals"):
            if getattr(self, name) < 1:
                errs.append(f"{name} must be >= 1, got {getattr(self, name)}")
        if self.aff_topk > self.aff_directions:
            errs.append(f"aff_topk ({self.aff_topk}) cannot exceed aff_directions ({self.aff_directions})")
        if self.kl_weight < 0:
            errs.append(f"kl_weight must be >= 0, got {self.kl_weight}")
        if self.kl_free_bits < 0:
            errs.append(f"kl_free_bits must be >= 0, got {self.kl_free_bits}")
        if self.displacement not in DISPLACEMENTS:
            errs.append(f"displacement {self.displacement!r} not one of {', '.join(DISPLACEMENTS)}")
        if self.frame not in FRAMES:
            errs.append(f"frame {self.frame!r} not one of {', '.join(FRAMES)}")
        if not isinstance(self.op_relative, bool):
            errs.append(f"op_relative must be true or false, got {self.op_relative!r}")
        if self.motion_field_dim < 0:
            errs.append(f"motion_field_dim must be >= 0 (0 = off), got {self.motion_field_dim}")
        elif self.motion_field_dim and self.displacement != "motion":
            errs.append(f"motion_field_dim={self.motion_field_dim} needs displacement='motion' (the field is the "
                        f"world-frame motion at each point), got displacement={self.displacement!r}; set "
                        f"motion_field_dim=0")
        for name in ("translation_scale", "rotation_scale", "displacement_clip"):
            if not getattr(self, name) > 0:
                errs.append(f"{name} must be > 0, got {getattr(self, name)}")
        if errs:
            raise ConfigError("invalid A3D config: " + "; ".join(errs))

    @property
    def n_base(self) -> int:
        return int(round(self.n_points * self.base_fraction))

    def to_dict(self) -> dict:
        d = asdict(self)
        d["sa"] = [asdict(s) for s in self.sa]
        d["fp"] = [list(f) for f in self.fp]
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "A3DConfig":
        reject_unknown_keys(d, {f.name for f in fields(cls)}, "A3D config key(s)")
        d = dict(d)
        if "sa" in d:
            d["sa"] = tuple(s if isinstance(s, SALevel) else SALevel(s["npoint"], s["radius"], s["nsample"],
                                                                    tuple(s["mlp"])) for s in d["sa"])
        if "fp" in d:
            d["fp"] = tuple(tuple(f) for f in d["fp"])
        return cls(**d)

    def with_(self, **kw) -> "A3DConfig":
        return replace(self, **kw)

    def inference_keys(self) -> set[str]:
        """Keys that may differ between a checkpoint and its use (they do not change the weights)."""
        return {"top_k", "proposals", "argmax_proposals"}

    def architecture_diff(self, other: "A3DConfig") -> list[str]:
        a, b = self.to_dict(), other.to_dict()
        skip = self.inference_keys() | {"aff_points", "aff_directions", "aff_topk", "kl_weight", "kl_free_bits"}
        return sorted(k for k in a if k not in skip and a[k] != b[k])


def parse_overrides(items: list[str]) -> dict:
    """`key=value` strings (value parsed as JSON when it can be) -> dict."""
    out = {}
    for it in items:
        if "=" not in it:
            raise ConfigError(f"override {it!r} must look like key=value")
        k, v = it.split("=", 1)
        try:
            out[k.strip()] = json.loads(v)
        except json.JSONDecodeError:
            out[k.strip()] = v
    return out

