"""Fast unit tests for `make mutation` of three rules without an env: every seed formula of
a3d_bench/seeds.py pinned to its documented value, the results store's resume rule
(a3d_bench/eval/results_store.py) and the privilege rule (a3d_bench/methods/env_access.py)."""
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


def test_a_results_folder_resumes_only_under_its_identity(tmp_path):
    """The results store's resume rule without a simulator: the same identity resumes, another is
    refused naming the differing keys, a foreign folder is never touched, --overwrite keeps foreign files."""
    import json

    import pytest

    from a3d_bench.eval.results_store import ResultsError, ResultsStore

    ident = {"eval": {"task": "push", "seed": 0}, "task_config": {"max_rotation": 5.0}}
    out = tmp_path / "run"
    ResultsStore(out, {"x": 1}, ident).write_episode(0, 0, {"success": True}, [{"reason": "ok"}])
    with pytest.raises(ResultsError, match="already holds results"):
        ResultsStore(out, {"x": 1}, ident)
    assert len(ResultsStore(out, {"x": 1}, ident, resume=True).done()) == 1
    other = {**ident, "task_config": {"max_rotation": 6.0}}
    with pytest.raises(ResultsError, match="another config .*task_config"):
        ResultsStore(out, {"x": 1}, other, resume=True)
    with pytest.raises(ResultsError, match="^--resume and --overwrite exclude each other$"):
        ResultsStore(out, {"x": 1}, ident, resume=True, overwrite=True)
    (out / "notes.txt").write_text("mine")
    ResultsStore(out, {"x": 1}, other, overwrite=True)
    assert (out / "notes.txt").read_text() == "mine" and not list((out / "episodes").glob("*.json"))
    assert json.loads((out / "config.json").read_text())["identity"] == other
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "data.txt").write_text("x")
    with pytest.raises(ResultsError, match="holds no a3d-bench results"):
        ResultsStore(foreign, {}, ident, overwrite=True)
    assert (foreign / "data.txt").exists()


def test_only_registered_privileged_methods_get_the_env():
    """The privilege rule without a simulator: the registry decides, a class attribute cannot."""
    import pytest

    from a3d_bench.methods import SupportMethod
    from a3d_bench.methods.env_access import BlindEnv, PrivilegedAccess, env_for
    from a3d_bench.methods.registry import is_privileged

    class Env:
        scene = "the scene"

        def privileged(self):
            return {"hidden": {"secret": 1.0}}

    class Asks(SupportMethod):
        needs_env = True
        method_name = "heuristic"  # claims a registered, unprivileged name

        def act(self, obs, context, env=None):
            return None

    class Oracle(Asks):
        method_name = "oracle"

    env = Env()
    assert is_privileged("oracle") and is_privileged("oracle-blind") and not is_privileged("heuristic")
    blind = env_for(Asks(), env)
    assert isinstance(blind, BlindEnv) and blind.scene == "the scene"
    with pytest.raises(PrivilegedAccess, match="^method 'heuristic' is not registered as privileged and may not "
                                               "use the simulator's 'privileged'"):
        blind.privileged()
    with pytest.raises(PrivilegedAccess, match="^method 'heuristic' may not change the env \\('scene'\\)$"):
        blind.scene = "changed"
    # naming itself after an oracle, or subclassing one, is not being the registered oracle
    assert isinstance(env_for(Oracle(), env), BlindEnv)
    from a3d_bench.methods.oracle import OracleSupport
    from a3d_bench.methods.oracle_blind import BlindOracleSupport

    class MyOracle(OracleSupport):
        pass

    assert isinstance(env_for(MyOracle(), env), BlindEnv)
    assert env_for(OracleSupport(), env) is env and env_for(BlindOracleSupport(), env) is env

    class Unnamed(SupportMethod):  # a method never registered: the refusal names its class
        needs_env = True

        def act(self, obs, context, env=None):
            return None

    with pytest.raises(PrivilegedAccess, match="^method 'Unnamed' is not registered"):
        env_for(Unnamed(), env).hidden
    class Quiet(SupportMethod):
        method_name = "random"

        def act(self, obs, context, env=None):
            return None
    assert env_for(Quiet(), env) is None
