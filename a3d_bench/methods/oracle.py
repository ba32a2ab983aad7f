"""`oracle`: tries many candidate supports from the saved simulator state and executes the best.

Candidates: `n_random` random supports, the heuristic's top points with jittered
directions, `n_spread` points spread over the base (the cloud's farthest-point prefix), each
approached along its normal raised to 45 deg: blocks from every side (rims, faces, both turning
senses), which random draws reach only by luck; and, on pick-up, `n_rim` grasps from above spread
around the rim (the top 10 % of the cloud in its farthest-point order): where the hidden load sits
decides which rim point lifts level, and the other candidates cluster on the far side. Each is simulated from a snapshot of the env and scored by its reward (ties:
smaller base motion). The headroom ceiling of the benchmark, and later a data source.

The search is wider on pull and screw (`SEARCH_SCALE`: the random, heuristic and spread counts
times 4), the tasks where the 40-candidate ceiling missed 90 % on train or validation and re-running
its lost episodes with 4x the candidates won many of them (probes/probe_oracle_headroom.py;
docs/results.md "Benchmark 1.0's calibration"): few of a drawer's points hold its carcass, few of a
table top's hold it against the thread. A count given explicitly is used as given on every task.
"""
from __future__ import annotations

import numpy as np

from ..provenance import BehaviourChange
from .base import Decision, SupportMethod, protocol_action
from .heuristic import UP, heuristic_scores, tilt_up, top_of_cloud
from .random import perturb_direction
from .registry import register_method

DEFAULT_COUNTS = {"n_random": 16, "n_heuristic": 8, "n_spread": 16}
SEARCH_SCALE = {"pull": 4, "screw": 4}  # a task's default counts are DEFAULT_COUNTS times this (1 elsewhere)


def rim_outline(xyz: np.ndarray, sectors: int = 36, keep: float = 0.9) -> np.ndarray:
    """(N,) bool: the top 10 % of the cloud (by height) that lies on its outline seen from above,
    i.e. within `keep` of the farthest top point from the centroid in its angular sector: a rim
    a hand can pinch, not the middle of a closed lid."""
    top = top_of_cloud(xyz[:, 2])
    rel = xyz[:, :2] - xyz[top, :2].mean(axis=0)
    r = np.linalg.norm(rel, axis=1)
    sector = ((np.arctan2(rel[:, 1], rel[:, 0]) + np.pi) / (2 * np.pi) * sectors).astype(int) % sectors
    far = np.zeros(sectors)
    np.maximum.at(far, sector[top], r[top])
    return top & (r >= keep * far[sector])


@register_method("oracle", privileged=True)
class OracleSupport(SupportMethod):
    role = "privileged reference"
    name = "oracle"
    arg_ranges = {"n_random": (0, None), "n_heuristic": (0, None), "n_spread": (0, None), "n_rim": (0, None)}
    needs_env = True
    behaviour_changes = (BehaviourChange("the pick-up fingers open across the wall (protocol_action)", ("pickup",)),
                         BehaviourChange("the grasps from above around the rim (n_rim)", ("pickup",)),
                         BehaviourChange("the search times SEARCH_SCALE", ("pull", "screw")))

    def __init__(self, seed: int = 0, n_random: int | None = None, n_heuristic: int | None = None,
                 n_spread: int | None = None, n_rim: int = 24):
        """n_random, n_heuristic, n_spread: None takes the task's default (DEFAULT_COUNTS x SEARCH_SCALE)."""
        self.seed, self.n_random, self.n_heuristic, self.n_spread = seed, n_random, n_heuristic, n_spread
        self.n_rim = n_rim
        self.rng = np.random.default_rng(seed)

    def counts(self, task: str) -> dict:
        """The candidate counts this oracle searches on `task` (explicit ones as given)."""
        scale = SEARCH_SCALE.get(task, 1)
        return {k: getattr(self, k) if getattr(self, k) is not None else v * scale for k, v in DEFAULT_COUNTS.items()}

    def reset(self, episode_seed: int) -> None:
        self.rng = np.random.default_rng([self.seed, episode_seed, 7])

    def candidates(self, obs) -> list:
        pts = obs.base_points.astype(np.float64)
        n = self.counts(obs.task)
        out = []
        for i in self.rng.integers(len(pts), size=n["n_random"]):
            out.append(protocol_action(obs, pts[i, :3], perturb_direction(pts[i, 3:6], 30.0, self.rng)))
        score, dirs = heuristic_scores(obs)
        order = np.argsort(-score)
        n_heuristic = n["n_heuristic"]
        top = [i for i in order[: max(1, 4 * n_heuristic)] if np.isfinite(score[i])]
        for k, i in enumerate(top[:: max(1, len(top) // max(1, n_heuristic))][: n_heuristic]):
            d = dirs[i] if k == 0 else perturb_direction(dirs[i], 20.0, self.rng)
            out.append(protocol_action(obs, pts[i, :3], d))
        spread = pts[: n["n_spread"]]  # the cloud is in farthest-point order: a prefix is spread out
        for p, d in zip(spread[:, :3], tilt_up(spread[:, 3:6], 45.0)):
            out.append(protocol_action(obs, p, d))
        if obs.task == "pickup" and self.n_rim:
            rim = pts[rim_outline(pts[:, :3])][: self.n_rim]  # still in farthest-point order: spread out
            out.extend(protocol_action(obs, p, UP) for p in rim[:, :3])
        return out

    def act(self, obs, context, env=None) -> Decision:
        if env is None:
            raise ValueError("the oracle needs the env (it simulates candidates from saved state)")
        snap = env.snapshot()
        self._prepare(env)
        best, best_key, pts = None, None, []
        for cand in self.candidates(obs):
            key = self._key(env, cand, snap)
            pts.append(cand.point)
            if best_key is None or key > best_key:
                best, best_key = cand, key
        return Decision(best, candidates=np.asarray(pts))

    def _prepare(self, env) -> None:
        """Hook before a decision's search (oracle-blind draws its imagined hidden parameters)."""

    def _key(self, env, cand, snap) -> tuple:
        """A candidate's rank (higher is better): simulated from `snap`, which is restored after."""
        res = env.run_attempt(cand)
        env.restore(snap)
        # invalid candidates (reward 0, no motion) must rank below every executable one
        return (res.reward, res.success, res.valid, -res.max_translation - res.max_rotation / 100.0)

    def config(self) -> dict:
        return {"seed": self.seed, "n_random": self.n_random, "n_heuristic": self.n_heuristic,
                "n_spread": self.n_spread, "n_rim": self.n_rim}

    def identity(self, task: str) -> dict:
        ident = {**super().identity(task), **self.counts(task)}  # the counts searched on this task
        if task != "pickup":  # n_rim acts on pick-up only: the other tasks' stored cells stay current
            ident.pop("n_rim")
        return ident
