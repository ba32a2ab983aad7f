"""Benchmark rules that no other test pins (issue 41): the seed spaces, a resume after the task's
physics changed, the dataset validator's label check, and A3D's context reaching the model through
the method. Each test's docstring names the rule and the mutation it fails on."""
from __future__ import annotations

import dataclasses
import json
import shutil

import h5py
import numpy as np
import pytest

from a3d_bench.workflows.generate import DATASET_SEED_OFFSET, GenerateConfig, generate
from a3d_bench.data.store import sha256_file, validate
from a3d_bench.eval.protocol import episode_seed
from a3d_bench.workflows.adapt import ADAPT_SEED_OFFSET


def test_seed_spaces_are_derived_as_documented_and_disjoint():
    """Rules: episode i of round k has seed base + 1_000_003 k + i (docs/protocol.md); a run's rounds
    never share a seed; evaluation, dataset and adaptation seeds never meet (mutations: round 2
    reusing round 1's seeds, another stride, overlapping offsets)."""
    assert [episode_seed(0, k, i) for k in range(3) for i in (0, 99)] == [0, 99, 1_000_003, 1_000_102,
                                                                          2_000_006, 2_000_105]
    assert episode_seed(1000, 2, 5) == 1000 + 2_000_006 + 5
    rounds = [{episode_seed(0, k, i) for i in range(100)} for k in range(3)]
    assert not (rounds[0] & rounds[1]) and not (rounds[1] & rounds[2]) and not (rounds[0] & rounds[2])
    # the largest evaluation seed any documented run uses (base seeds 0 and 1000, 3 rounds x 100)
    # sits far below the dataset space, which sits below the adaptation space
    eval_max = max(episode_seed(b, 2, 99) for b in (0, 1000))
    data = GenerateConfig("screw", samples=10_000, seed=0)
    assert [data.episode_seed(i) for i in (0, 5)] == [DATASET_SEED_OFFSET, DATASET_SEED_OFFSET + 5]
    data_max = GenerateConfig("screw", samples=10_000, seed=5).episode_seed(100_000)
    assert eval_max < DATASET_SEED_OFFSET <= data_max < ADAPT_SEED_OFFSET
    from a3d_bench.workflows.adapt import AdaptConfig

    adapt = AdaptConfig("model.pt", "data", "out")
    assert adapt.episode_seed(0, 0) == ADAPT_SEED_OFFSET and adapt.episode_seed(1, 0) == ADAPT_SEED_OFFSET + 1_000
    assert AdaptConfig("model.pt", "data", "out", seed=1).episode_seed(0, 0) == ADAPT_SEED_OFFSET + 1_000_003


def test_a_resume_after_the_tasks_physics_changed_is_refused(tmp_path, monkeypatch):
    """Rule: a stored run resumes only under the same resolved task config, a changed task default
    included (mutation: task_config dropped from the evaluation's identity)."""
    from a3d_bench.eval.results_store import ResultsError
    from a3d_bench.eval.runner import EvalConfig, evaluate
    from a3d_bench.tasks import ENV_CLASSES

    cfg = EvalConfig("screw", "none", episodes=2, rounds=1)
    out = tmp_path / "run"
    evaluate(cfg, out=out, progress=False)
    cls = ENV_CLASSES["screw"]
    # the same command after a code change of the task's physics (no --set: the default moved)
    monkeypatch.setattr(cls, "default_config", cls.default_config.with_(strength_scale=cls.default_config.strength_scale * 2))
    with pytest.raises(ResultsError, match="another config.*task_config"):
        evaluate(dataclasses.replace(cfg, episodes=3), out=out, progress=False, resume=True)
    assert len(list((out / "episodes").glob("*.json"))) == 2  # the stored episodes are kept


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    return generate(GenerateConfig("push", samples=10, seed=2, out=str(tmp_path_factory.mktemp("d"))), progress=False)


def _rehash(d):
    man = json.loads((d / "manifest.json").read_text())
    man["sha256"] = sha256_file(d / "data.h5")
    (d / "manifest.json").write_text(json.dumps(man))


def test_the_validator_checks_labels_against_their_rows(tiny, tmp_path):
    """Rule: a row's success label and reward follow from what it records under the dataset's task
    config (mutation: a success whose stored displacement is past the threshold validates)."""
    assert validate(tiny) == []
    with h5py.File(tiny / "data.h5", "r") as f:
        success, valid = f["success"][...], f["valid"][...]
    assert success.any(), "the tiny dataset needs a successful row"
    i = int(np.flatnonzero(success)[0])
    bad = tmp_path / "moved"
    shutil.copytree(tiny, bad)
    with h5py.File(bad / "data.h5", "r+") as f:
        f["max_translation"][i] = 0.05  # 5 cm: past push's 2 cm, yet labelled success
    _rehash(bad)  # a consistent manifest: only the label check can see it
    problems = validate(bad)
    assert any(f"success labels contradict their rows at samples [{i}]" in p for p in problems), problems
    assert any("rewards differ" in p for p in problems), problems
    # the other way: a valid, complete, still attempt labelled failure
    j = int(np.flatnonzero(~success & valid)[0])
    flipped = tmp_path / "flipped"
    shutil.copytree(tiny, flipped)
    with h5py.File(flipped / "data.h5", "r+") as f:
        f["max_translation"][j], f["max_rotation"][j], f["goal_completion"][j] = 0.001, 0.1, 1.0
    _rehash(flipped)
    assert any(f"samples [{j}]" in p for p in validate(flipped))
    assert validate(tiny) == []  # the original is untouched


def test_a3ds_context_reaches_the_model_through_the_method():
    """Rule: `a3d` conditions its decision on the episode's failed attempts when called as the
    evaluation loop calls it, and `a3d-no-adapt` does not (mutation: A3DSupport.act passing an empty
    context, which would turn A3D into its own w/o Adaptation ablation). The network is a freshly
    initialised small one (what is tested is the path of the context, not what a network learned)."""
    import torch

    from a3d_bench.eval.runner import make_env
    from a3d_bench.methods import ContextEntry
    from a3d_bench.methods.a3d import A3DNoAdapt, A3DSupport
    from a3d_bench.models.config import A3DConfig
    from a3d_bench.models.networks import A3DModel
    from sizes import SMALL_A3D

    torch.manual_seed(0)
    model = A3DModel(A3DConfig.from_dict({**SMALL_A3D, "task": "screw"})).eval()
    env = make_env("screw", "train", {"max_attempts": 2})
    try:
        obs, _ = env.reset(seed=7)
        a3d, blind = A3DSupport.from_model(model), A3DNoAdapt.from_model(model)
        a3d.reset(7)
        first = a3d.act(obs, []).action
        _, _, _, _, info = env.step(first)
        res = info["result"]
        failed = [ContextEntry(obs, first, res.m, res.translation, res.rotation, "displaced",
                               np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.3]))]  # the base turned 17 deg about z
        decisions = {}
        for name, m in (("a3d", a3d), ("blind", blind)):
            out = []
            for ctx in ([], failed):
                m.reset(7)  # the same proposal noise for both calls
                out.append(m.act(obs, ctx).action)
            decisions[name] = out
        a_none, a_ctx = decisions["a3d"]
        assert np.linalg.norm(a_none.point - a_ctx.point) > 1e-3 or \
            np.linalg.norm(a_none.direction - a_ctx.direction) > 1e-3, "the context did not reach A3D"
        b_none, b_ctx = decisions["blind"]
        np.testing.assert_array_equal(b_none.point, b_ctx.point)
        np.testing.assert_array_equal(b_none.direction, b_ctx.direction)
    finally:
        env.close()


def test_only_methods_registered_privileged_reach_the_hidden_state():
    """Rule: the simulator's hidden state reaches a method only if the registry says it is privileged,
    whatever the method's own attributes (mutation: the protocol handing `env` to every `needs_env`
    method, as before)."""
    from a3d_bench.eval.runner import make_env
    from a3d_bench.eval.protocol import run_episode
    from a3d_bench.methods import Decision, SupportMethod, registry
    from a3d_bench.methods.env_access import BlindEnv, PrivilegedAccess, env_for

    seen = {}

    class Peeker(SupportMethod):
        needs_env = True  # claims the env, as an oracle does

        def act(self, obs, context, env=None):
            seen[self.method_name] = env.privileged()["hidden"]
            return Decision(None)

    names = ("test-peeker", "test-peeker-privileged")
    registry.register_method(names[0])(type("BlindPeeker", (Peeker,), {}))
    registry.register_method(names[1], privileged=True)(type("PrivilegedPeeker", (Peeker,), {}))
    env = make_env("screw", "train", {"max_attempts": 1})
    try:
        blind = run_episode(env, registry.make_method(names[0]), 3)
        assert blind.attempts[0].result.reason == "method_error" and names[0] not in seen
        assert isinstance(env_for(registry.make_method(names[0]), env.unwrapped), BlindEnv)
        with pytest.raises(PrivilegedAccess, match="not registered as privileged"):
            env_for(registry.make_method(names[0]), env.unwrapped).snapshot()
        run_episode(env, registry.make_method(names[1]), 3)
        assert seen[names[1]] == env.unwrapped.privileged()["hidden"]
        # the shipped registrations: only the oracles are privileged; the heuristic gets nothing
        assert {n for n in registry.list_methods() if registry.is_privileged(n)} - set(names) == {"oracle", "oracle-blind"}
        assert env_for(registry.make_method("heuristic"), env.unwrapped) is None
    finally:
        env.close()
        for n in names:
            registry._METHODS.pop(n, None)
            registry._PRIVILEGED.discard(n)
