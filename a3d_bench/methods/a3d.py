"""`a3d` and its ablations: the learned support affordance with interaction-context adaptation.

    a3d          affordance over all base points -> top-K points -> M cVAE proposals each ->
                 the scoring module's best (K = M = 50: 2,500 candidates); the episode's
                 interaction context conditions all three networks at every new attempt.
    a3d-no-topk  the affordance argmax point only, with 100 cVAE proposals there (the paper's w/o Top-K).
    a3d-no-adapt the same checkpoint with the interaction context removed (always empty).

The checkpoint defaults to the one shipped for the task (assets/checkpoints/a3d-TASK.pt; benchmark
1.0's are trained on the 5.0.0 sets, docs/results.md); pass `--method-arg checkpoint=PATH` for
your own (`a3d-bench train`). The orientation is completed from the chosen
direction as the protocol defines (roll 0; pick-up: fingers across the wall, as the heuristic).
Candidates whose gripper start pose would hold an observed point or go below the table are
dropped before the argmax (the start-pose rule every proposing method follows, methods/start_pose.py:
the executor refuses those and the attempt is spent); `--method-arg start_check=false` ranks all of
them, as the paper's pipeline does.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from ..models.inputs import observation_inputs, to_world_directions, to_world_points
from ..models.pointnet2 import fuse_batchnorm
from ..provenance import BehaviourChange
from .base import Decision, protocol_action
from .checkpointed import SCALE_TO_RANGE, CheckpointedMethod
from .registry import register_method
from .start_pose import startable

# The height (m) every base is shown at where the task's training bases are of one size class:
# push and pull train on drawers alone and meet taller furniture on validation and test, which the
# absolute-radius PointNet++ and the grasp-relative E_rel (in m) read as other geometry. 0.20 m is
# the median height of the training drawers (docs/design.md gives the figures; the median of
# catalog 2.0's stays within 2 cm of it: tests/learned/test_operation_frame.py). For 1.0, whether and
# at what height it is used is decided on validation with the 1.0 checkpoints. Screw and pick-up
# are shown as observed.
TRAINING_BASE_HEIGHT = {"push": 0.2, "pull": 0.2}


@register_method("a3d")
class A3DSupport(CheckpointedMethod):
    name = "a3d"
    arg_ranges = {"top_k": (1, None), "proposals": (1, None), "scale_to": SCALE_TO_RANGE}
    use_topk = True
    use_context = True
    checkpoint_prefix, label, train_command = "a3d", "A3D", "a3d-bench train"
    behaviour_changes = (
        BehaviourChange("the start-pose check; on pick-up also the fingers across the wall (R[:, 1])"),
        BehaviourChange("every base shown at the training bases' height (TRAINING_BASE_HEIGHT)", ("push", "pull")),
    )
    training_base_height = TRAINING_BASE_HEIGHT

    def __init__(self, checkpoint: str | None = None, seed: int = 0, top_k: int | None = None,
                 proposals: int | None = None, allow_other_benchmark: bool = False, start_check: bool = True,
                 scale_to: float | None = None):
        super().__init__(checkpoint, seed, scale_to)
        self.start_check = bool(start_check)
        self.allow_other_benchmark = bool(allow_other_benchmark)
        self.top_k, self.proposals = (int(top_k) if top_k else None), (int(proposals) if proposals else None)

    def load(self, path: Path, task: str):
        from ..models.checkpoint import load_model

        model, meta = load_model(path, task=task, allow_other_benchmark=self.allow_other_benchmark)
        fuse_batchnorm(model)  # exact in eval mode: each Linear -> BatchNorm pair becomes one Linear
        return model, meta

    @classmethod
    def from_model(cls, model, meta: dict | None = None, **kwargs) -> "A3DSupport":
        """The method around a model in memory (online adaptation's, a test's) instead of a checkpoint
        file: bound to the model's task; `meta` is the checkpoint dict it came from, if any. The model is
        used as it is (no batch-norm fusion: it may still be trained)."""
        m = cls(**kwargs)
        m.model, m.task, m.meta = model, model.cfg.task, dict(meta or {})
        return m

    def act(self, obs, context, env=None) -> Decision:
        cfg = self.bound_to(obs.task)
        x = observation_inputs(obs, context, cfg, scale_to=self.shown_height(obs.task))
        out = self.model.decide(x, self.top_k, self.proposals, use_topk=self.use_topk,
                                use_context=self.use_context, generator=self.generator)
        cloud = to_world_points(x, x["points"][0, :, :3])  # the model works in its input frame
        p = cloud[out["candidate_idx"][0]].numpy().astype(np.float64)  # (C, 3): every candidate
        d = to_world_directions(x, out["candidate_dir"][0]).numpy().astype(np.float64)
        scores = self.candidate_scores(x, out)
        if self.start_check:
            scores[~torch.as_tensor(startable(obs, p, d))] = -torch.inf
        best = int(scores.argmax())  # unchecked: the model's own choice (decide's best)
        return Decision(protocol_action(obs, p[best], d[best]),
                        scores=self._scores_on_cloud(obs, x, out["affordance"][0]),
                        candidates=cloud[out["top_points"][0]].numpy())

    def candidate_scores(self, x: dict, out: dict) -> torch.Tensor:
        """(C,) what the candidates are ranked by: the scoring module's value (a copy, so masking it
        leaves `out` intact). A subclass may rank by another rule over the same candidates."""
        return out["candidate_score"][0].clone()

    @staticmethod
    def _scores_on_cloud(obs, x, aff: torch.Tensor) -> np.ndarray:
        """The affordance of the model's base points carried to every observed base point (nearest)."""
        base = x["is_base"][0]
        src = to_world_points(x, x["points"][0, base, :3])
        dst = torch.as_tensor(obs.base_points[:, :3], dtype=torch.float32)
        nn_idx = torch.cdist(dst, src).argmin(-1)
        return aff[base][nn_idx].clamp(0, 1).numpy()

    def config(self) -> dict:
        c = {**self.checkpoint_config(),
             "top_k": self.top_k or (self.model.cfg.top_k if self.model else None),
             "proposals": self.proposals or (self.model.cfg.proposals if self.model else None),
             "use_topk": self.use_topk, "use_context": self.use_context, "start_check": self.start_check}
        if self.checkpoint_sha256:
            c["checkpoint_sha256"] = self.checkpoint_sha256
        if self.meta:
            from ..models.checkpoint import checkpoint_benchmark

            c["dataset"] = self.meta.get("dataset")
            c["trained_on_benchmark"] = checkpoint_benchmark(self.meta)
        if self.allow_other_benchmark:
            c["allow_other_benchmark"] = True
        return {**c, **self.scale_config()}


@register_method("a3d-no-topk")
class A3DNoTopK(A3DSupport):
    name = "a3d-no-topk"
    use_topk = False


@register_method("a3d-no-adapt")
class A3DNoAdapt(A3DSupport):
    name = "a3d-no-adapt"
    use_context = False
