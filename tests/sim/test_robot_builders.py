"""The robots' URDF builders are parsed once per env and reused by every rebuilt scene
(sim/robot_builders.py): the parse happens once, and an episode built from reused builders is
bit-identical to one whose robots were parsed afresh."""
from __future__ import annotations

import numpy as np

import a3d_bench.tasks.base_env as base_env
from a3d_bench.eval.runner import make_env
from episodes import record_episode
from mani_skill.utils.building.urdf_loader import URDFLoader


def record(env, seed: int) -> dict:
    return record_episode(env, seed, method_seed=3)


def test_robots_are_parsed_once_per_env(monkeypatch):
    parses = []
    parse = URDFLoader.parse

    def counted(self, *args, **kwargs):
        parses.append(args[0])
        return parse(self, *args, **kwargs)

    monkeypatch.setattr(URDFLoader, "parse", counted)
    env = make_env("screw", "train")
    try:
        built = len(parses)
        assert built == 2, parses  # the tool arm and the support gripper
        for seed in (1, 2, 3):
            env.reset(seed=seed)
        assert len(parses) == built, parses[built:]
    finally:
        env.close()


def test_reused_builders_make_the_same_episode_as_a_fresh_parse(monkeypatch):
    seeds = [4, 11]
    env = make_env("push", "train")
    try:
        cached = [record(env, s) for s in seeds]
    finally:
        env.close()
    monkeypatch.setattr(base_env, "install_cached_urdf_loader", lambda scene, cache: None)  # ManiSkill's loader
    env = make_env("push", "train")
    try:
        assert not env.unwrapped._robot_builders
        fresh = [record(env, s) for s in seeds]
    finally:
        env.close()
    for a, b in zip(cached, fresh):
        assert a["rows"] == b["rows"]
        assert all(np.array_equal(x, y) for x, y in zip(a["clouds"], b["clouds"]))


def test_the_parse_key_covers_every_loader_setting():
    from a3d_bench.sim.robot_builders import CachedURDFLoader

    fresh = URDFLoader()
    settings = set(vars(fresh)) | {k for k, v in vars(URDFLoader).items()
                                   if not k.startswith("__") and not callable(v)
                                   and not isinstance(v, (property, staticmethod, classmethod))}
    assert settings, "a fresh loader should have settings"
    assert settings <= set(CachedURDFLoader.KEYED_SETTINGS), settings - set(CachedURDFLoader.KEYED_SETTINGS)
    loader = CachedURDFLoader({})
    key = loader._key("a.urdf", None, None)
    loader.fix_root_link = not loader.fix_root_link
    assert loader._key("a.urdf", None, None) != key  # a changed setting is another parse
