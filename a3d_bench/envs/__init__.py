"""Every ManiSkill3 env of a3d-bench, registered with Gymnasium on import (as `import mani_skill.envs`).

The four task envs live in a3d_bench/tasks/ (one file per task: screw.py, push.py, pull.py,
pickup.py, on the shared scene of tasks/base_env.py); this package adds the asset-check env
`A3D-PartDrop-v1` (part_drop.py) and `A3DGymWrapper` (gym_wrapper.py: Gymnasium's conventions
through ManiSkill's CPUGymWrapper). `a3d_bench.tasks` itself stays light (task names, configs,
actions, observations) and loads the env classes on first use of `ENV_CLASSES`.
`gym.make("a3d_bench.envs:A3D-Screw-v4")` imports this package first (Gymnasium's module:id form),
so ManiSkill's own scripts reach the envs by that id.
"""
from ..tasks import ENV_CLASSES
from .part_drop import ENV_ID as PART_DROP_ENV_ID

ENV_IDS = tuple(cls.env_id for cls in ENV_CLASSES.values()) + (PART_DROP_ENV_ID,)
from .gym_wrapper import A3DGymWrapper  # noqa: E402,F401
