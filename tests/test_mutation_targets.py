"""Fast unit tests of the seed module for `make mutation` (the seeds' derivation without an env):
every formula of a3d_bench/seeds.py pinned to its documented value."""
from __future__ import annotations

from a3d_bench import seeds


def test_every_seed_formula_is_the_documented_one():
    assert seeds.STRIDE == 1_000_003 and seeds.DATASET_OFFSET == 10 ** 9 and seeds.ADAPT_OFFSET == 2 * 10 ** 9
    assert seeds.evaluation_seed(7, 2, 5) == 7 + 2 * 1_000_003 + 5
    assert seeds.dataset_seed(3, 11) == 10 ** 9 + 3 * 1_000_003 + 11
    assert seeds.adaptation_seed(2, 4, 9) == 2 * 10 ** 9 + 2 * 1_000_003 + 4 * 1_000 + 9
    assert seeds.method_episode_seed(5, 123) == 5 * 1_000_003 + 123
    assert seeds.a3d_batch_seed(1, 2, 3) == 1_000_003 + 2 * 100_003 + 3
    assert seeds.dp3_batch_seed(2, 9) == 2 * 1_000_003 + 9
    assert seeds.adapt_batch_seed(1, 3, 2, 4) == 1_000_003 + 3 * 1_009 + 2 * 101 + 4
    assert all(isinstance(v, int) for v in (seeds.evaluation_seed(1, 1, 1), seeds.dataset_seed(1, 1),
                                            seeds.adaptation_seed(1, 1, 1)))
