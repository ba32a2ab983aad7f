"""Rules: each task's benchmark version (benchmark 1.0: one for all four), the pick-up load prior,
and a checkpoint trained on another version of its task refusing to load (docs/design.md,
"Versions per task")."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench import BENCHMARK_VERSION, TASK_VERSIONS, benchmark_version
from a3d_bench.tasks.defaults import LOAD_MASS, LOAD_OFFSET, TASK_DEFAULTS
from a3d_bench.tasks.hidden import HiddenParam, draw_hidden
from a3d_bench.tasks.registration import TASKS


def test_each_task_has_a_version_and_its_env_id_says_which():
    assert set(TASK_VERSIONS) == set(TASKS)
    assert BENCHMARK_VERSION == max(TASK_VERSIONS.values(), key=lambda v: tuple(map(int, v.split("."))))
    assert benchmark_version() == BENCHMARK_VERSION
    # ManiSkill's convention: a task whose semantics change gets a new env id version; benchmark 1.0
    # bumped the four together to one suffix that none of them had used
    from a3d_bench.tasks.registration import RETIRED_IDS

    assert BENCHMARK_VERSION == "1.0" and set(TASK_VERSIONS.values()) == {"1.0"}
    for task, env_id in TASKS.items():
        assert env_id.endswith("-v4"), (task, env_id)
        assert not any(old.split("-v")[0] == env_id.split("-v")[0] and old.endswith("-v4") for old in RETIRED_IDS)
    assert {i.split("-v")[0] for i in RETIRED_IDS} == {i.split("-v")[0] for i in TASKS.values()}
    with pytest.raises(KeyError, match="unknown task 'lift'; valid: screw, push, pull, pickup"):
        benchmark_version("lift")


def test_every_pickup_episode_carries_a_load_and_none_is_the_empty_object():
    prior = TASK_DEFAULTS["pickup"].hidden_prior
    draws = [draw_hidden(prior, s) for s in range(200)]
    off = np.array([d["load_offset"] for d in draws])
    mass = np.array([d["load_mass"] for d in draws])
    assert off.min() >= LOAD_OFFSET[0] > 0 and off.max() <= LOAD_OFFSET[1]
    assert mass.min() >= LOAD_MASS[0] > 0 and mass.max() <= LOAD_MASS[1]
    assert off.max() - off.min() > 0.5 and mass.max() - mass.min() > 1.0  # the whole range is drawn
    assert LOAD_MASS == (1.5, 3.5)  # benchmark 1.0: the heaviest lifted total stays within 2 x 3 kg
    assert "mass_scale" not in draws[0]  # the load is the mass: the empty object's is the catalog's
    empty = draw_hidden(prior, 7, "none")
    assert empty["load_mass"] == 0.0 and empty["load_offset"] == 0.0


def test_a_nominal_off_the_prior_must_be_declared():
    with pytest.raises(ValueError, match="needs lo <= nominal <= hi"):
        HiddenParam("load", 0.0, 0.3, 0.9)
    assert HiddenParam("load", 0.0, 0.3, 0.9, nominal_off_prior=True).draw(np.random.default_rng(0)) >= 0.3
    with pytest.raises(ValueError, match="needs lo <= hi"):
        HiddenParam("load", 0.0, 0.9, 0.3, nominal_off_prior=True)


def test_the_oracles_rim_candidates_lie_on_the_outline_not_on_a_closed_lid():
    from a3d_bench.methods.oracle import rim_outline

    rng = np.random.default_rng(0)
    n = 2000
    r = 0.1 * np.sqrt(rng.uniform(0, 1, n))  # a closed lid of radius 10 cm at z = 0.2
    a = rng.uniform(0, 2 * np.pi, n)
    lid = np.c_[r * np.cos(a), r * np.sin(a), np.full(n, 0.2)]
    b = rng.uniform(0, 2 * np.pi, n)
    wall = np.c_[0.1 * np.cos(b), 0.1 * np.sin(b), rng.uniform(0, 0.17, n)]  # below the top 10 %
    xyz = np.r_[lid, wall]
    keep = rim_outline(xyz)
    radius = np.linalg.norm(xyz[:, :2], axis=1)
    assert keep.sum() > 50 and not keep[n:].any()  # only top points
    assert radius[keep].min() >= 0.085  # the lid's edge, not its middle
    angles = np.degrees(np.arctan2(xyz[keep, 1], xyz[keep, 0]))
    assert np.ptp(angles) > 340  # all the way round
