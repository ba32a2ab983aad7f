"""A ManiSkill BaseEnv whose per-step reward and success hooks are unused (we score elsewhere)."""
from __future__ import annotations

import torch
from mani_skill.envs.sapien_env import BaseEnv


class UnscoredEnv(BaseEnv):
    """The a3d-bench envs score whole support attempts themselves, not ManiSkill control steps."""

    def evaluate(self):
        return {}

    def compute_dense_reward(self, obs, action, info):
        return torch.zeros(self.num_envs)

    def compute_normalized_dense_reward(self, obs, action, info):
        return torch.zeros(self.num_envs)
