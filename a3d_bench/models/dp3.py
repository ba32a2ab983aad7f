"""DP3 (3D Diffusion Policy, Ze et al. 2024) as a support-action policy: the baseline of the paper.

Architecture facts from the DP3 authors' code (YanjieZe/3D-Diffusion-Policy), reimplemented:
- encoder (their `PointNetEncoderXYZ`): per point Linear 3->64->128->256, each with LayerNorm and
  ReLU, max-pool over the points, Linear 256->64 + LayerNorm; here on the base part's cloud (xyz,
  centred on its centroid, `n_points` of its farthest-point prefix);
- the "state" (their `agent_pos`, the robot's own state): p_op and the tool's grasp pose (position
  and the 6-D rotation of its first two axes) through an MLP (64, 64) (one model per task, so the
  task needs no input); `grasp_state=False` is p_op alone, as checkpoints before the operation frame;
- the inputs and the action live in the operation frame (operation_frame.py, the one A3D uses:
  z up, x the tool's motion axis or the centroid -> p_op direction, origin the base's centroid);
  `frame="world"` keeps the world's axes (checkpoints before it);
- the denoiser: their conditional 1-D UNet does not take a horizon of 1 (a stride-2 down/up pair
  turns length 1 into 2), and a support action is one step, so a FiLM-conditioned residual MLP
  denoises the 6-D action instead (each block: Linear, Mish, then scale and shift from the
  condition [point feature, state feature, diffusion-step embedding (128, sinusoidal + MLP)]);
- diffusers' DDIMScheduler: 100 training / 10 inference steps, `squaredcos_cap_v2`, clip_sample,
  prediction type `sample`; a limits normaliser maps actions to [-1, 1] (fitted on the training
  set, stored in the checkpoint; points are already metric and centred).
The action is [support point relative to the centroid (3), approach direction (3)] in that frame;
the method maps it back to the world, the point onto the base cloud, and renormalises the direction.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

import torch
from torch import nn

import numpy as np

from .. import torch_device as draws
from ..errors import ConfigError, reject_unknown_keys
from ..operation_frame import from_frame, grasp_in_frame, operation_yaw, to_frame

ACTION_DIM = 6
FRAMES = ("operation", "world")


class DP3ConfigError(ConfigError):
    """A DP3 config value outside what the model accepts."""


@dataclass(frozen=True)
class DP3Config:
    task: str = "screw"
    n_points: int = 512
    encoder_dim: int = 64
    state_dim: int = 64
    step_embed_dim: int = 128
    hidden_dim: int = 256
    n_blocks: int = 3
    train_timesteps: int = 100
    inference_steps: int = 10
    frame: str = "operation"   # FRAMES: where the cloud, the state and the action live
    grasp_state: bool = True   # the state holds the tool's grasp pose beside p_op

    def __post_init__(self):
        from ..tasks import TASKS

        if self.task not in TASKS:
            raise DP3ConfigError(f"DP3Config.task must be one of {', '.join(TASKS)}, got {self.task!r}")
        if self.frame not in FRAMES:
            raise DP3ConfigError(f"DP3Config.frame must be one of {', '.join(FRAMES)}, got {self.frame!r}")
        if not isinstance(self.grasp_state, bool):
            raise DP3ConfigError(f"DP3Config.grasp_state must be true or false, got {self.grasp_state!r}")
        for f in fields(self):
            v = getattr(self, f.name)
            if f.type == "int" and (not isinstance(v, int) or isinstance(v, bool) or v < 1):
                raise DP3ConfigError(f"DP3Config.{f.name} must be a whole number >= 1, got {v!r}")
        if self.inference_steps > self.train_timesteps:
            raise DP3ConfigError(f"inference_steps ({self.inference_steps}) must be <= train_timesteps "
                                 f"({self.train_timesteps})")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "DP3Config":
        reject_unknown_keys(d, {f.name for f in fields(cls)}, "DP3Config key(s)", DP3ConfigError)
        return cls(**d)

    @property
    def state_inputs(self) -> int:
        return 3 + (9 if self.grasp_state else 0)


def policy_inputs(cfg: DP3Config, base_xyz: np.ndarray, p_op: np.ndarray, tool_grasp: np.ndarray | None,
                  scale: np.ndarray | None = None):
    """The policy's inputs for a batch: base_xyz (B, n, 3) world, p_op (B, 3), tool_grasp (B, 7) ->
    (xyz (B, n, 3), state (B, state_inputs)) float32 tensors in the model's frame, and the frame
    (centre (B, 3), yaw (B,), scale (B,) or None) that `action_to_frame` / `action_to_world` use.
    `scale`, if given, multiplies every position about the centre (the cloud, p_op, the grasp's
    position): the shown height of models/inputs.py scale_about_height. In the world frame the
    arithmetic keeps the inputs' dtypes (float32 clouds), as the checkpoints before the frame ran."""
    centre = base_xyz.mean(axis=1)
    xyz, op = base_xyz - centre[:, None], p_op - centre
    if scale is not None:
        xyz, op = xyz * scale[:, None, None], op * scale[:, None]
    yaw = np.zeros(len(centre))
    if cfg.frame != "world":
        if tool_grasp is None:
            raise ValueError("DP3 in the operation frame needs the tool grasp pose (tool_grasp)")
        yaw = operation_yaw(cfg.task, p_op, tool_grasp, centre)
        xyz, op = to_frame(xyz, yaw), to_frame(op, yaw)
    state = [op]
    if cfg.grasp_state:
        if tool_grasp is None:
            raise ValueError("DP3 with grasp_state needs the tool grasp pose (tool_grasp)")
        g = grasp_in_frame(tool_grasp, centre, yaw)
        if scale is not None:
            g = np.concatenate([g[:, :3] * scale[:, None], g[:, 3:]], axis=1)
        state.append(g)
    state = state[0] if len(state) == 1 else np.concatenate(state, axis=1)
    as_t = lambda a: torch.as_tensor(np.asarray(a, dtype=np.float32))  # noqa: E731
    return as_t(xyz), as_t(state), (centre, yaw, scale)


def action_to_frame(cfg: DP3Config, point: np.ndarray, direction: np.ndarray, frame) -> np.ndarray:
    """World support points / directions (B, 3) -> the (B, 6) action in the model's frame."""
    centre, yaw, scale = frame
    p, d = point - centre, direction
    if scale is not None:
        p = p * scale[:, None]
    if cfg.frame != "world":
        p, d = to_frame(p, yaw), to_frame(d, yaw)
    return np.concatenate([p, d], axis=1)


def action_to_world(cfg: DP3Config, action: np.ndarray, frame) -> tuple[np.ndarray, np.ndarray]:
    """(B, 6) actions in the model's frame (float64) -> world (points (B, 3), directions (B, 3))."""
    centre, yaw, scale = frame
    p, d = action[:, :3], action[:, 3:]
    if cfg.frame != "world":
        p, d = from_frame(p, yaw), from_frame(d, yaw)
    if scale is not None:
        p = p / scale[:, None]
    return p + centre, d


def _ln_mlp(dims: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for a, b in zip(dims[:-1], dims[1:]):
        layers += [nn.Linear(a, b), nn.LayerNorm(b), nn.ReLU()]
    return nn.Sequential(*layers)


class PointNetEncoderXYZ(nn.Module):
    def __init__(self, out_dim: int = 64):
        super().__init__()
        self.mlp = _ln_mlp([3, 64, 128, 256])
        self.head = nn.Sequential(nn.Linear(256, out_dim), nn.LayerNorm(out_dim))

    def forward(self, xyz: torch.Tensor) -> torch.Tensor:  # (B, N, 3) -> (B, out_dim)
        return self.head(self.mlp(xyz).max(dim=1).values)


def step_embedding(t: torch.Tensor, dim: int) -> torch.Tensor:
    """Sinusoidal embedding of diffusion steps (B,) -> (B, dim)."""
    half = dim // 2
    freqs = torch.exp(-math.log(10000.0) * torch.arange(half, dtype=torch.float32, device=t.device) / max(half - 1, 1))
    a = t.float()[:, None] * freqs[None]
    return torch.cat([a.sin(), a.cos()], dim=-1)


class FiLMBlock(nn.Module):
    def __init__(self, dim: int, cond_dim: int):
        super().__init__()
        self.lin = nn.Linear(dim, dim)
        self.act = nn.Mish()
        self.film = nn.Linear(cond_dim, 2 * dim)

    def forward(self, h: torch.Tensor, cond: torch.Tensor) -> torch.Tensor:
        scale, shift = self.film(cond).chunk(2, dim=-1)
        return h + self.act(self.lin(h) * (1 + scale) + shift)


class DP3Policy(nn.Module):
    def __init__(self, cfg: DP3Config):
        super().__init__()
        self.cfg = cfg
        self.encoder = PointNetEncoderXYZ(cfg.encoder_dim)
        self.state = nn.Sequential(nn.Linear(cfg.state_inputs, cfg.state_dim), nn.ReLU(), nn.Linear(cfg.state_dim, cfg.state_dim))
        e = cfg.step_embed_dim
        self.step_mlp = nn.Sequential(nn.Linear(e, 4 * e), nn.Mish(), nn.Linear(4 * e, e))
        cond = cfg.encoder_dim + cfg.state_dim + e
        self.inp = nn.Linear(ACTION_DIM, cfg.hidden_dim)
        self.blocks = nn.ModuleList(FiLMBlock(cfg.hidden_dim, cond) for _ in range(cfg.n_blocks))
        self.out = nn.Linear(cfg.hidden_dim, ACTION_DIM)
        # the limits normaliser: action = lo + (x + 1) / 2 * (hi - lo); fitted by `fit_normaliser`
        self.register_buffer("act_lo", -torch.ones(ACTION_DIM))
        self.register_buffer("act_hi", torch.ones(ACTION_DIM))

    # ---- normaliser
    def fit_normaliser(self, actions: torch.Tensor) -> None:
        lo, hi = actions.min(0).values, actions.max(0).values
        self.act_lo.copy_(lo - 1e-3)  # a margin: a constant dimension must not divide by zero
        self.act_hi.copy_(hi + 1e-3)

    def normalise(self, a: torch.Tensor) -> torch.Tensor:
        return 2 * (a - self.act_lo) / (self.act_hi - self.act_lo) - 1

    def unnormalise(self, x: torch.Tensor) -> torch.Tensor:
        return self.act_lo + (x.clamp(-1, 1) + 1) / 2 * (self.act_hi - self.act_lo)

    # ---- network
    def condition(self, xyz: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        """Point and state features (B, encoder_dim + state_dim): computed once per decision."""
        return torch.cat([self.encoder(xyz), self.state(state)], dim=-1)

    def denoise(self, x: torch.Tensor, t: torch.Tensor, obs_cond: torch.Tensor) -> torch.Tensor:
        cond = torch.cat([obs_cond, self.step_mlp(step_embedding(t, self.cfg.step_embed_dim))], dim=-1)
        h = self.inp(x)
        for b in self.blocks:
            h = b(h, cond)
        return self.out(h)

    def scheduler(self):
        from diffusers import DDIMScheduler

        return DDIMScheduler(num_train_timesteps=self.cfg.train_timesteps, beta_schedule="squaredcos_cap_v2",
                             clip_sample=True, prediction_type="sample", set_alpha_to_one=True, steps_offset=0)

    def loss(self, xyz, state, action, noise_sched, generator: torch.Generator | None = None) -> torch.Tensor:
        """Denoising loss (prediction type `sample`: the network predicts the clean normalised action)."""
        x0 = self.normalise(action)
        noise = draws.randn(x0.shape, generator, x0.device)
        t = draws.randint(self.cfg.train_timesteps, (len(x0),), generator, x0.device)
        xt = noise_sched.add_noise(x0, noise, t)
        return nn.functional.mse_loss(self.denoise(xt, t, self.condition(xyz, state)), x0)

    @torch.no_grad()
    def sample(self, xyz, state, generator: torch.Generator | None = None, steps: int | None = None,
               samples: int = 1) -> torch.Tensor:
        """(B * samples, 6) actions in metric units (input b's samples together): DDIM from noise in
        `steps` (default inference_steps). The conditioning is computed once per input; the first
        sample of each input is the one a single draw (samples=1) gives."""
        sched = self.scheduler()
        sched.set_timesteps(steps or self.cfg.inference_steps)
        cond = self.condition(xyz, state)
        x = torch.randn((len(xyz), ACTION_DIM), generator=generator)  # each input's first sample: a single draw's
        if samples > 1:  # then the others (one randn of them all: torch draws a batch otherwise than row by row)
            cond = cond.repeat_interleave(samples, dim=0)
            rest = torch.randn((len(xyz), samples - 1, ACTION_DIM), generator=generator)
            x = torch.cat([x[:, None], rest], dim=1).reshape(-1, ACTION_DIM)
        for t in sched.timesteps:
            pred = self.denoise(x, t.expand(len(x)), cond)
            x = sched.step(pred, t, x, generator=generator).prev_sample
        return self.unnormalise(x)
