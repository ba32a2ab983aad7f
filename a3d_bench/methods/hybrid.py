"""`hybrid`: the paper's data-collection sampler: each attempt's support comes from the random
sampler with probability `random_weight`, from the side sampler (methods/side.py: blocks from the
side, the paper's "designated regions" beyond the heuristic's) with probability `side_weight`, else
from the heuristic. `last_source` says which. With `side_weight` 0 (the default) the draws are those of
the two-source sampler of datasets <= 3.0.0, bit for bit."""
from __future__ import annotations

import numpy as np

from .base import Decision, SupportMethod
from .heuristic import HeuristicSupport
from .random import RandomSupport
from .registry import register_method
from .side import SideSampler


def check_weights(random_weight: float, side_weight: float) -> None:
    """The mixture's weights: random in [0, 1], side in [0, 1 - random] (the heuristic takes the rest)."""
    if not 0.0 <= random_weight <= 1.0:
        raise ValueError(f"random_weight must be in [0, 1], got {random_weight}")
    if not 0.0 <= side_weight <= 1.0 - random_weight + 1e-12:
        raise ValueError(f"side_weight must be in [0, 1 - random_weight] = [0, {1.0 - random_weight:g}], "
                         f"got {side_weight}")


@register_method("hybrid")
class HybridSampler(SupportMethod):
    name = "hybrid"
    arg_ranges = {"random_weight": (0.0, 1.0), "side_weight": (0.0, 1.0)}

    def __init__(self, seed: int = 0, random_weight: float = 0.5, side_weight: float = 0.0):
        check_weights(random_weight, side_weight)
        self.seed, self.random_weight, self.side_weight = seed, random_weight, side_weight
        self.random, self.heuristic, self.side = RandomSupport(seed), HeuristicSupport(seed), SideSampler(seed)
        self.rng = np.random.default_rng(seed)
        self.last_source = ""

    def reset(self, episode_seed: int) -> None:
        self.rng = np.random.default_rng([self.seed, episode_seed, 3])
        self.random.reset(episode_seed)
        self.heuristic.reset(episode_seed)
        self.side.reset(episode_seed)

    def act(self, obs, context, env=None) -> Decision:
        u = self.rng.random()
        if u < self.random_weight:
            self.last_source, source = "random", self.random
        elif u < self.random_weight + self.side_weight:
            self.last_source, source = "side", self.side
        else:
            self.last_source, source = "heuristic", self.heuristic
        return source.act(obs, context)

    def config(self) -> dict:
        out = {"seed": self.seed, "random_weight": self.random_weight}
        if self.side_weight:
            out["side_weight"] = self.side_weight
        return out
