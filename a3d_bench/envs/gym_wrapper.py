"""The A3D envs under Gymnasium's conventions: ManiSkill's own CPUGymWrapper (numpy, unbatched
reward / terminated / truncated / info, as ManiSkill documents for CPU users) with the observation
left as the env returns it.

Why the observation is passed through (docs/design.md, "ManiSkill's conventions"): an A3D
observation is one scene's `Observation`, whose first axis is the part (base, operated part), not
the scene, and whose attributes (`task`, `part_names`) the methods read. CPUGymWrapper's unbatching
squeezes a leading axis of size 1, which on pick-up (one part) would turn the (1, N, 6) cloud into
(N, 6), outside the observation space, and it would return a plain dict without the attributes.
"""
from __future__ import annotations

from gymnasium.utils import RecordConstructorArgs
from mani_skill.utils import common
from mani_skill.utils.wrappers.gymnasium import CPUGymWrapper


class A3DGymWrapper(CPUGymWrapper, RecordConstructorArgs):
    """CPUGymWrapper for an A3D env: Gymnasium's scalar conventions, the Observation untouched."""

    def __init__(self, env):
        RecordConstructorArgs.__init__(self)
        CPUGymWrapper.__init__(self, env)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(common.to_numpy(action))
        reward, terminated, truncated = (common.unbatch(common.to_numpy(x)) for x in (reward, terminated, truncated))
        info = {k: (common.unbatch(common.to_numpy(v)) if k in ("success", "fail", "elapsed_steps") else v)
                for k, v in info.items()}
        return obs, float(reward), bool(terminated), bool(truncated), info

    def reset(self, *, seed=None, options=None):
        return self.env.reset(seed=seed, options=options)
