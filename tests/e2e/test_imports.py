"""Import boundaries: the layers that do not simulate (data, models, training, report, the task
names) must not import ManiSkill or SAPIEN (their import costs 3-7 s per CLI call), and
`import a3d_bench.envs` registers every env without ManiSkill's TimeLimit wrapper."""
from __future__ import annotations

import subprocess
import sys

import pytest

LIGHT = ["a3d_bench", "a3d_bench.cli", "a3d_bench.tasks", "a3d_bench.tasks.support",
         "a3d_bench.tasks.observation", "a3d_bench.data.samples", "a3d_bench.data.store",
         "a3d_bench.models.config", "a3d_bench.training.train", "a3d_bench.training.dp3_train",
         "a3d_bench.results.table", "a3d_bench.methods", "a3d_bench.tasks.defaults", "a3d_bench.results.compare"]


def _loaded_after(statement: str, modules: list[str]) -> dict[str, bool]:
    code = f"import sys\n{statement}\nprint(repr({{m: m in sys.modules for m in {modules!r}}}))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return eval(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("module", LIGHT)
def test_non_simulating_layers_do_not_import_maniskill(module):
    loaded = _loaded_after(f"import {module}", ["mani_skill", "sapien"])
    assert loaded == {"mani_skill": False, "sapien": False}, f"import {module} pulled in {loaded}"


def test_importing_envs_registers_every_env_without_the_time_limit_wrapper():
    import gymnasium

    import a3d_bench.envs
    from a3d_bench.tasks import TASKS

    assert set(TASKS.values()) <= set(a3d_bench.envs.ENV_IDS)
    for env_id in TASKS.values():
        assert env_id in gymnasium.registry, env_id
        assert tuple(gymnasium.registry[env_id].additional_wrappers) == (), env_id


def test_registering_an_unknown_task_names_the_known_ones():
    from a3d_bench.tasks.registration import register_task

    with pytest.raises(ValueError, match="unknown task 'stack'.*screw, push, pull, pickup"):
        register_task("stack")
