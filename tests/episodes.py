"""An episode as the sim tests compare it: the assembly, every attempt's row (its timing left out)
and the cloud each attempt saw, from the protocol's own `run_episode` with a seeded random method."""
from __future__ import annotations

from a3d_bench.eval.protocol import run_episode
from a3d_bench.methods import make_method


def record_episode(env, seed: int, method_seed: int = 5) -> dict:
    rec = run_episode(env, make_method("random", seed=method_seed), seed)
    return {"assembly": rec.assembly,
            "rows": [{k: v for k, v in a.row().items() if k != "method_time"} for a in rec.attempts],
            "clouds": [a.observation.points.copy() for a in rec.attempts]}
