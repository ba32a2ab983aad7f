"""`dp3`: 3D Diffusion Policy (the paper's DP3 baseline) as a support method, from a checkpoint.

The base part's cloud (its first `n_points` in farthest-point order, centred), p_op and the tool's
grasp pose, in the operation frame that A3D uses too, condition a DDIM sampler (10 steps) over the
action [support point, direction] (models/dp3.py); the action is mapped back to the world, the sampled
point is mapped to the nearest point of the base's observed cloud and the direction renormalised
(reflected upward if it points below the horizon, as the other methods' directions). No
interaction context: every attempt samples afresh (with its own noise). Trained by imitation on the
successful attempts of an interaction dataset (`a3d-bench train --method dp3`). The checkpoint
defaults to assets/checkpoints/dp3-TASK.pt; `--method-arg checkpoint=PATH` for your own.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from ..seeds import method_episode_seed
from ..digest import sha256_file
from ..models.dp3 import action_to_world, policy_inputs
from .a3d import CHECKPOINT_DIR
from .base import Decision, SupportMethod, protocol_action
from .registry import register_method


@register_method("dp3")
class DP3Support(SupportMethod):
    name = "dp3"
    arg_ranges = {"steps": (1, 1000)}
    revisions = {"pickup": 2}  # 2: the pick-up fingers open across the wall (protocol_action)

    def __init__(self, checkpoint: str | None = None, seed: int = 0, steps: int | None = None):
        self.checkpoint, self.seed = checkpoint, int(seed)
        self.steps = int(steps) if steps else None
        self.model, self.meta, self.task = None, {}, None
        self.checkpoint_sha256: str | None = None
        self.generator = torch.Generator().manual_seed(self.seed)

    def bind(self, task: str) -> None:
        from ..models.checkpoint import CheckpointError
        from ..models.checkpoint import load_dp3

        path = Path(self.checkpoint) if self.checkpoint else CHECKPOINT_DIR / f"dp3-{task}.pt"
        if not path.is_file():
            raise CheckpointError(f"no DP3 checkpoint for task {task!r} at {path}; train one with "
                                  f"`a3d-bench train --method dp3` and pass --method-arg checkpoint=PATH")
        self.model, self.meta = load_dp3(path, task)
        self.task, self.path = task, path
        self.checkpoint_sha256 = sha256_file(path)

    def reset(self, episode_seed: int) -> None:
        self.generator = torch.Generator().manual_seed(method_episode_seed(self.seed, episode_seed))

    def act(self, obs, context, env=None) -> Decision:
        if self.model is None or self.task != obs.task:
            self.bind(obs.task)
        cfg = self.model.cfg
        base = obs.base_points[None, :cfg.n_points, :3].astype(np.float32)
        xyz, state, frame = policy_inputs(cfg, base, np.asarray(obs.p_op)[None], np.asarray(obs.tool_grasp)[None])
        a = self.model.sample(xyz, state, self.generator, self.steps).numpy().astype(np.float64)
        point, d = (v[0] for v in action_to_world(cfg, a, frame))
        cloud = obs.base_points[:, :3]
        i = int(np.argmin(np.linalg.norm(cloud - point, axis=1)))
        if not np.all(np.isfinite(d)) or np.linalg.norm(d) < 1e-6:
            d = obs.base_points[i, 3:6].astype(np.float64)
        d = d / np.linalg.norm(d)
        if d[2] < 0:
            d[2] = -d[2]
        return Decision(protocol_action(obs, cloud[i], d), candidates=np.asarray([cloud[i]], dtype=np.float64))

    def config(self) -> dict:
        c = {"checkpoint": str(getattr(self, "path", self.checkpoint)), "seed": self.seed,
             "steps": self.steps or (self.model.cfg.inference_steps if self.model else None)}
        if self.checkpoint_sha256:
            c["checkpoint_sha256"] = self.checkpoint_sha256
        if self.meta:
            c["dataset"] = self.meta.get("dataset")
            c["trained_on_benchmark"] = self.meta.get("benchmark_version")
        return c
