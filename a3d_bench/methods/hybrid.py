"""`hybrid`: the paper's data-collection sampler: each attempt's support comes from the random
sampler with probability `random_weight`, else from the heuristic. `last_source` says which."""
from __future__ import annotations

import numpy as np

from .base import Decision, SupportMethod
from .heuristic import HeuristicSupport
from .random import RandomSupport
from .registry import register_method


@register_method("hybrid")
class HybridSampler(SupportMethod):
    name = "hybrid"
    arg_ranges = {"random_weight": (0.0, 1.0)}

    def __init__(self, seed: int = 0, random_weight: float = 0.5):
        if not 0.0 <= random_weight <= 1.0:
            raise ValueError(f"random_weight must be in [0, 1], got {random_weight}")
        self.seed, self.random_weight = seed, random_weight
        self.random, self.heuristic = RandomSupport(seed), HeuristicSupport(seed)
        self.rng = np.random.default_rng(seed)
        self.last_source = ""

    def reset(self, episode_seed: int) -> None:
        self.rng = np.random.default_rng([self.seed, episode_seed, 3])
        self.random.reset(episode_seed)
        self.heuristic.reset(episode_seed)

    def act(self, obs, context, env=None) -> Decision:
        use_random = self.rng.random() < self.random_weight
        self.last_source = "random" if use_random else "heuristic"
        return (self.random if use_random else self.heuristic).act(obs, context)

    def config(self) -> dict:
        return {"seed": self.seed, "random_weight": self.random_weight}
