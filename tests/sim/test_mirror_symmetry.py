"""The screw task is mirror-symmetric (issue 54 item 5): an attempt and its mirror image (the scene
reflected in the world's xz-plane, the support reflected, the thread hand swapped) give the same
verdict and mirrored motions, measured on random supports on train desks (probes/probe_mirror_screw.py
holds the pairing; docs/results.md the 600-attempt study)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

PROBE = Path(__file__).resolve().parents[2] / "probes" / "probe_mirror_screw.py"


@pytest.fixture(scope="module")
def probe():
    spec = importlib.util.spec_from_file_location("probe_mirror_screw", PROBE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def one_attempt_screw_env():
    from a3d_bench.tasks.make import make_env

    env = make_env("screw", "train", {"max_attempts": 1})
    yield env
    env.close()


def test_every_train_desk_has_its_mirror_pairs(probe, one_attempt_screw_env):
    pairs = probe.mirror_pairs(one_attempt_screw_env.unwrapped.catalog, "train")
    assert len(pairs) == len(one_attempt_screw_env.unwrapped.catalog.split_assemblies("screw", "train"))


def test_mirrored_attempts_give_the_same_verdict_and_mirrored_motion(probe, one_attempt_screw_env):
    from a3d_bench.methods import make_method

    method = make_method("random")
    method.bind("screw")
    pairs = probe.mirror_pairs(one_attempt_screw_env.unwrapped.catalog, "train")
    rows = [probe.pair(one_attempt_screw_env, method, seed, *pairs[seed % len(pairs)]) for seed in range(12)]
    same = sum(r["success"][0] == r["success"][1] for r in rows)
    opposite = sum(np.sign(r["yaw"][0]) == -np.sign(r["yaw"][1]) for r in rows if abs(r["yaw"][0]) > 0.5)
    moved = sum(abs(r["yaw"][0]) > 0.5 for r in rows)
    rel = np.median([abs(abs(r["yaw"][0]) - abs(r["yaw"][1])) / max(abs(r["yaw"][0]), 0.5) for r in rows])
    assert same >= 10, rows
    assert moved >= 8 and opposite == moved, rows   # the mirror turns the other way, always
    assert rel < 0.1, rel                          # by the same amount, within 10 % (median)


def test_a_mirror_without_the_thread_hand_swapped_is_not_the_same_attempt(probe, one_attempt_screw_env):
    """The negative control: reflecting the scene and the support but keeping the thread's hand drags
    the base the same way round as the original, so the comparison above measures the symmetry, not
    a tolerance that anything would pass."""
    from a3d_bench.methods import make_method

    method = make_method("random")
    method.bind("screw")
    pairs = probe.mirror_pairs(one_attempt_screw_env.unwrapped.catalog, "train")
    kept = [probe.pair(one_attempt_screw_env, method, seed, *pairs[seed % len(pairs)], swap_hand=False)["yaw"]
            for seed in range(4)]
    moved = [(y0, y1) for y0, y1 in kept if abs(y0) > 0.5 and abs(y1) > 0.5]
    assert len(moved) >= 3 and all(np.sign(y0) == np.sign(y1) for y0, y1 in moved), kept
