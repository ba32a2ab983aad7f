"""`hybrid`: the paper's data-collection sampler: each attempt's support comes from the random
sampler with probability `random_weight`, from the side sampler (methods/side.py: blocks from the
side, the paper's "designated regions" beyond the heuristic's) with probability `side_weight`, from
the face sampler (methods/face.py: anywhere on the face the operation loads) with probability
`face_weight`, else from the heuristic. `last_source` says which. Within benchmark 0.3 a zero
`side_weight` gave the two-source sampler's draws of datasets <= 3.0.0 bit for bit, and a zero
`face_weight` those of datasets <= 3.2.0; benchmark 1.0's start-pose rule (every source offers up to
32 candidates, `start_check`) draws otherwise.

`random_max_tilt` is the random source's largest angle between a support's direction and the
surface normal at its point (the random baseline's 30 deg by default). A wider one decorrelates the
direction from the face: with 30 deg a top-face point never gets a direction tilted 45 deg toward
the push, so nothing in the data says that such a support fails, and a critic trained on it rates
that pair like the back-face blocks that succeed (docs/results.md, "A3D on push")."""
from __future__ import annotations

import numpy as np

from ..provenance import SAMPLER_SETTINGS
from .base import Decision, SupportMethod
from .face import FaceSampler
from .heuristic import HeuristicSupport
from .random import DEFAULT_MAX_TILT, RandomSupport
from .registry import register_method
from .side import SideSampler


def check_weights(random_weight: float, side_weight: float, face_weight: float = 0.0) -> None:
    """The mixture's weights: random in [0, 1], side in [0, 1 - random], face in [0, 1 - random -
    side] (the heuristic takes the rest)."""
    if not 0.0 <= random_weight <= 1.0:
        raise ValueError(f"random_weight must be in [0, 1], got {random_weight}")
    if not 0.0 <= side_weight <= 1.0 - random_weight + 1e-12:
        raise ValueError(f"side_weight must be in [0, 1 - random_weight] = [0, {1.0 - random_weight:g}], "
                         f"got {side_weight}")
    if not 0.0 <= face_weight <= 1.0 - random_weight - side_weight + 1e-12:
        raise ValueError(f"face_weight must be in [0, 1 - random_weight - side_weight] = "
                         f"[0, {1.0 - random_weight - side_weight:g}], got {face_weight}")


@register_method("hybrid")
class HybridSampler(SupportMethod):
    role = "data sampler"
    name = "hybrid"
    arg_ranges = {"random_weight": (0.0, 1.0), "side_weight": (0.0, 1.0), "face_weight": (0.0, 1.0),
                  "random_max_tilt": (0.0, 90.0), "face_top_band": (0.0, 1.0)}

    def __init__(self, seed: int = 0, random_weight: float = 0.5, side_weight: float = 0.0,
                 random_max_tilt: float = DEFAULT_MAX_TILT, face_weight: float = 0.0, face_top_band: float = 0.0,
                 start_check: bool = True):
        check_weights(random_weight, side_weight, face_weight)
        self.seed, self.random_weight, self.side_weight = seed, random_weight, side_weight
        self.face_weight = float(face_weight)
        self.face_top_band = float(face_top_band)  # the face sampler's top band behind the edge (methods/face.py)
        self.random_max_tilt = float(random_max_tilt)
        self.start_check = bool(start_check)  # the start-pose rule, passed to every source
        self.random = RandomSupport(seed, max_tilt=self.random_max_tilt, start_check=self.start_check)
        self.heuristic = HeuristicSupport(seed, start_check=self.start_check)
        self.side = SideSampler(seed, start_check=self.start_check)
        self.face = FaceSampler(seed, top_band=self.face_top_band, start_check=self.start_check)
        self.rng = np.random.default_rng(seed)
        self.last_source = ""

    def reset(self, episode_seed: int) -> None:
        self.rng = np.random.default_rng([self.seed, episode_seed, 3])
        self.random.reset(episode_seed)
        self.heuristic.reset(episode_seed)
        self.side.reset(episode_seed)
        self.face.reset(episode_seed)

    def act(self, obs, context, env=None) -> Decision:
        u = self.rng.random()
        if u < self.random_weight:
            self.last_source, source = "random", self.random
        elif u < self.random_weight + self.side_weight:
            self.last_source, source = "side", self.side
        elif u < self.random_weight + self.side_weight + self.face_weight:
            self.last_source, source = "face", self.face
        else:
            self.last_source, source = "heuristic", self.heuristic
        return source.act(obs, context)

    def config(self) -> dict:
        out = SAMPLER_SETTINGS.written({"seed": self.seed, "random_weight": self.random_weight,
                                        "side_weight": self.side_weight, "face_weight": self.face_weight,
                                        "face_top_band": self.face_top_band, "random_max_tilt": self.random_max_tilt})
        return {**out, "start_check": self.start_check}
