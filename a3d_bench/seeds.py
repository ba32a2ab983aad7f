"""Every seed the benchmark derives, in one place: the three disjoint spaces of episode seeds and the
per-episode / per-step streams derived from a run's own seed.

Episode seeds (what `env.reset(seed=...)` gets; docs/protocol.md "Seeds and results"):
    evaluation  base + STRIDE k + i                       (round k, episode i; base 0 for the table,
                                                            1000 for model selection)
    dataset     DATASET_OFFSET + seed STRIDE + i           (a dataset's episode i)
    adaptation  ADAPT_OFFSET + seed STRIDE + 1000 r + i     (online adaptation, round r, episode i)
STRIDE is a prime above any per-round episode count, so a run's rounds never share a seed, and the
offsets keep the three spaces apart for every base below DATASET_OFFSET (tests/sim/test_protocol_rules.py).
Streams (a method's noise per episode, a trainer's batch per step) mix their run's seed in by the
same stride, so two runs with other seeds draw other numbers. Changing any formula here changes
published episodes, datasets and trained weights: it is a benchmark-version change.
"""
from __future__ import annotations

STRIDE = 1_000_003
DATASET_OFFSET = 1_000_000_000
ADAPT_OFFSET = 2_000_000_000


def evaluation_seed(base_seed: int, round_index: int, episode_index: int) -> int:
    return int(base_seed + STRIDE * round_index + episode_index)


def dataset_seed(seed: int, episode_index: int) -> int:
    return int(DATASET_OFFSET + seed * STRIDE + episode_index)


def adaptation_seed(seed: int, round_index: int, episode_index: int) -> int:
    return int(ADAPT_OFFSET + seed * STRIDE + round_index * 1_000 + episode_index)


def method_episode_seed(method_seed: int, episode_seed: int) -> int:
    """A method's random stream for one episode (A3D's proposal noise, DP3's sampler)."""
    return int(method_seed * STRIDE + int(episode_seed))


def a3d_batch_seed(seed: int, stage: int, step: int) -> int:
    """A3D training: the batch of `step` of stage `stage` (scoring 0, proposal 1, affordance 2)."""
    return int(seed * STRIDE + stage * 100_003 + step)


def dp3_batch_seed(seed: int, step: int) -> int:
    return int(seed * STRIDE + step)


def adapt_batch_seed(seed: int, round_index: int, stage: int, update: int) -> int:
    return int(seed * STRIDE + round_index * 1_009 + stage * 101 + update)
