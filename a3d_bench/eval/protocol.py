"""Running the protocol: one episode = reset(seed) then up to `max_attempts` support attempts;
a failed attempt's (O, u, m) joins the interaction context given to the method next time.

Seeds: episode i of round k uses seed = base_seed + 1_000_003 * k + i, stored with every row,
so any episode can be re-run exactly with `run_episode(env, method, seed)`.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..seeds import evaluation_seed
from ..methods.base import ContextEntry, Decision, SupportMethod
from ..methods.env_access import env_for
from ..tasks.support import InvalidAction, SupportAction


@dataclass
class AttemptRecord:
    episode_seed: int
    attempt: int
    decision: Decision
    observation: object
    result: object  # AttemptResult
    method_time: float
    source: str = ""  # which sampler chose the action (a hybrid sampler's `last_source`, else the method)
    op_direction: np.ndarray | None = None  # privileged label: the operation's true direction

    def row(self) -> dict:
        r = self.result.summary()
        a = self.decision.action if isinstance(self.decision.action, SupportAction) else None
        r.update(episode_seed=self.episode_seed, attempt=self.attempt, method_time=self.method_time,
                 p_sp=None if a is None else np.round(a.point, 6).tolist(),
                 direction=None if a is None else np.round(a.direction, 6).tolist(),
                 rotation_matrix=None if a is None else np.round(a.rotation.reshape(-1), 6).tolist(),
                 p_op=np.round(self.observation.p_op, 6).tolist())
        return r


@dataclass
class EpisodeRecord:
    seed: int
    assembly: str
    furniture_type: str
    attempts: list[AttemptRecord] = field(default_factory=list)
    hidden: dict = field(default_factory=dict)  # the episode's hidden draw (labels, never observed)

    @property
    def success(self) -> bool:
        return any(a.result.success for a in self.attempts)

    def row(self) -> dict:
        first = self.attempts[0].result if self.attempts else None
        return {"seed": self.seed, "assembly": self.assembly, "furniture_type": self.furniture_type,
                "success": self.success, "first_attempt_success": bool(first and first.success),
                "attempts": len(self.attempts),
                "final_reason": self.attempts[-1].result.reason if self.attempts else "",
                "max_translation": max((a.result.max_translation for a in self.attempts), default=0.0),
                "max_rotation": max((a.result.max_rotation for a in self.attempts), default=0.0),
                **{f"hidden_{k}": v for k, v in sorted(self.hidden.items())}}


def episode_seed(base_seed: int, round_index: int, episode_index: int) -> int:
    return evaluation_seed(base_seed, round_index, episode_index)


def run_episode(env, method: SupportMethod, seed: int) -> EpisodeRecord:
    """Run one episode; a method that raises or returns garbage costs a failed attempt, never a crash."""
    u = env.unwrapped
    observe_final, u.observe_final = u.observe_final, False  # the last observation is never read
    try:
        return _run_episode(env, u, method, seed)
    finally:
        u.observe_final = observe_final


def _run_episode(env, u, method: SupportMethod, seed: int) -> EpisodeRecord:
    obs, info = env.reset(seed=seed)
    method.reset(seed)
    privileged = u.privileged()  # labels only: never in what the method sees (nor in `info`)
    rec = EpisodeRecord(seed, info["assembly"], info["furniture_type"], hidden=dict(privileged["hidden"]))
    op_direction = privileged["op_direction"]
    context: list[ContextEntry] = []
    handed = env_for(method, u)  # the env only for methods registered privileged (methods/env_access.py)
    for k in range(u.cfg.max_attempts):
        t0 = time.perf_counter()
        try:
            decision = method.act(obs, list(context), env=handed)
            if not isinstance(decision, Decision):
                decision = Decision(InvalidAction("type", f"method returned {type(decision).__name__}, "
                                                          "not a Decision"))
        except Exception as e:  # noqa: BLE001 - a crashing method is a failed attempt
            decision = Decision(InvalidAction("method_error", f"{type(e).__name__}: {e}"))
        dt = time.perf_counter() - t0
        next_obs, _, terminated, _, info = env.step(decision.action)
        done = bool(terminated)  # a (1,) tensor: ManiSkill's batched form for the one scene
        res = info["result"]
        source = getattr(method, "last_source", "") or method.name
        rec.attempts.append(AttemptRecord(seed, k, decision, obs, res, dt, source, op_direction))
        op_direction = u.privileged()["op_direction"]
        if res.success or done:
            break
        action = decision.action if isinstance(decision.action, SupportAction) else None
        context.append(ContextEntry(obs, action, res.m, res.translation, res.rotation, res.reason, res.motion))
        obs = next_obs
    return rec
