"""`dp3`: 3D Diffusion Policy (the paper's DP3 baseline) as a support method, from a checkpoint.

The base part's cloud (its first `n_points` in farthest-point order, centred), p_op and the tool's
grasp pose, in the operation frame that A3D uses too, condition a DDIM sampler (10 steps) over the
action [support point, direction] (models/dp3.py); the action is mapped back to the world, the sampled
point is mapped to the nearest point of the base's observed cloud and the direction renormalised
(reflected upward if it points below the horizon, as the other methods' directions). Of
START_CANDIDATES samples (one batch) the first whose start pose is clear is executed (the start-pose
rule of methods/start_pose.py; `start_check=False`: the first sample). No
interaction context: every attempt samples afresh (with its own noise). Trained by imitation on the
successful attempts of an interaction dataset (`a3d-bench train --method dp3`). The checkpoint
defaults to assets/checkpoints/dp3-TASK.pt; `--method-arg checkpoint=PATH` for your own.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..models.dp3 import action_to_world, policy_inputs
from ..models.inputs import observation_scale
from ..provenance import BehaviourChange
from .base import Decision, protocol_action
from .checkpointed import SCALE_TO_RANGE, CheckpointedMethod
from .registry import register_method
from .start_pose import START_CANDIDATES, first_startable


@register_method("dp3")
class DP3Support(CheckpointedMethod):
    name = "dp3"
    checkpoint_prefix, label, train_command = "dp3", "DP3", "a3d-bench train --method dp3"
    arg_ranges = {"steps": (1, 1000), "scale_to": SCALE_TO_RANGE}
    behaviour_changes = (BehaviourChange("the pick-up fingers open across the wall (protocol_action)", ("pickup",)),)

    def __init__(self, checkpoint: str | None = None, seed: int = 0, steps: int | None = None,
                 scale_to: float | None = None, start_check: bool = True):
        super().__init__(checkpoint, seed, scale_to)
        self.steps = int(steps) if steps else None
        self.start_check = bool(start_check)

    def load(self, path: Path, task: str):
        from ..models.checkpoint import load_dp3

        return load_dp3(path, task)

    def act(self, obs, context, env=None) -> Decision:
        cfg = self.bound_to(obs.task)
        base = obs.base_points[None, :cfg.n_points, :3].astype(np.float32)
        xyz, state, frame = policy_inputs(cfg, base, np.asarray(obs.p_op)[None], np.asarray(obs.tool_grasp)[None],
                                          observation_scale(obs.base_points, self.shown_height(obs.task)))
        n = START_CANDIDATES if self.start_check else 1
        a = self.model.sample(xyz, state, self.generator, self.steps, samples=n).numpy().astype(np.float64)
        frame = tuple(None if f is None else np.repeat(f, n, axis=0) for f in frame)
        points, dirs = action_to_world(cfg, a, frame)
        cloud = obs.base_points[:, :3]
        chosen, actions = [], []
        for point, d in zip(points, dirs):
            i = int(np.argmin(np.linalg.norm(cloud - point, axis=1)))
            if not np.all(np.isfinite(d)) or np.linalg.norm(d) < 1e-6:
                d = obs.base_points[i, 3:6].astype(np.float64)
            d = d / np.linalg.norm(d)
            if d[2] < 0:
                d[2] = -d[2]
            chosen.append(i)
            actions.append(protocol_action(obs, cloud[i], d))
        k = first_startable(obs, actions)
        return Decision(actions[k], candidates=np.asarray([cloud[chosen[k]]], dtype=np.float64))

    def config(self) -> dict:
        c = {**self.checkpoint_config(),
             "steps": self.steps or (self.model.cfg.inference_steps if self.model else None),
             "start_check": self.start_check}
        if self.checkpoint_sha256:
            c["checkpoint_sha256"] = self.checkpoint_sha256
        if self.meta:
            c["dataset"] = self.meta.get("dataset")
            c["trained_on_benchmark"] = self.meta.get("benchmark_version")
        return {**c, **self.scale_config()}
