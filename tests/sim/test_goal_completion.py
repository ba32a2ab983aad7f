"""Goal completion is how far the operated part really moved relative to the base, measured here
independently from the simulator's poses at every control step (not from the env's own progress
bookkeeping): the screw leg's turn about its axis, the drawer's travel along its rail, the lifted
object's centre of mass. An unsupported base is dragged along, so the part moves little relative
to it; a good support lets the operation complete."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.eval.runner import make_env
from a3d_bench.geometry import quat_to_mat
from a3d_bench.methods import make_method
from a3d_bench.sim.builders import actor_pose, rigid_component

SEEDS = {"screw": 1, "push": 2, "pull": 2, "pickup": 3}


def _relative_motion(u) -> float:
    """Where the part is now relative to where it started (m or deg, as goal_amount)."""
    b = actor_pose(u.active.base)
    Rb = quat_to_mat(b[3:])
    if u.task_category == "pickup":
        body = rigid_component(u.active.base)
        return float((body.entity_pose * body.cmass_local_pose).p[2])
    o = actor_pose(u.active.operated)
    if u.task_category == "screw":
        rel = Rb.T @ quat_to_mat(o[3:])
        axis = np.asarray(u.active.spec.coupling.axis, dtype=float)
        x = np.cross(axis, [1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.cross(axis, [0.0, 1.0, 0.0])
        x /= np.linalg.norm(x)
        y = np.cross(axis, x)
        v = rel @ x  # a vector perpendicular to the axis, turned by the leg's rotation relative to the base
        return float(np.degrees(np.arctan2(v @ y, v @ x)))
    return float((Rb.T @ (o[:3] - b[:3])) @ np.asarray(u.active.spec.coupling.axis))


def _measure(u, action) -> tuple[float, object]:
    """Run one attempt; return the part's motion over its operation, unwrapped, and the result."""
    trace, ended = [], []
    cls = type(u)
    begin, follow, end = cls._begin_operation, cls._follow_with_tool, cls._end_operation

    def on_begin(self):
        trace.append(_relative_motion(self))
        begin(self)

    def on_step(self):  # every control step of the operation (and of pick-up's lowering: not traced)
        follow(self)
        if not ended:
            trace.append(_relative_motion(self))

    def on_end(self):
        ended.append(True)
        trace.append(_relative_motion(self))
        end(self)

    cls._begin_operation, cls._follow_with_tool, cls._end_operation = on_begin, on_step, on_end
    try:
        res = u.run_attempt(action)
    finally:
        cls._begin_operation, cls._follow_with_tool, cls._end_operation = begin, follow, end
    x = np.asarray(trace)
    if u.task_category == "screw":  # unwrap the angle; tightening is -hand x the angle
        x = np.degrees(np.unwrap(np.radians(x))) * -u.hand
    elif u.task_category == "push":  # push closes: the travel shortens
        x = -x
    return float(x[-1] - x[0]), res


@pytest.mark.parametrize("task", ["screw", "push", "pull", "pickup"])
def test_goal_completion_is_the_parts_real_motion(task):
    env = make_env(task, "train", {"max_attempts": 1, "hidden": "none", "max_translation": 0.05,
                                   "max_rotation": 20.0})
    try:
        u = env.unwrapped
        outcomes = {}
        for name in ("none", "oracle"):
            obs, _ = env.reset(seed=SEEDS[task])
            m = make_method(name, n_random=4, n_heuristic=2, n_spread=4) if name == "oracle" else make_method(name)
            m.reset(SEEDS[task])
            action = m.act(obs, [], env=u).action
            moved, res = _measure(u, action)
            outcomes[name] = (moved / u.goal_amount(), res.goal_completion)
            assert res.goal_completion == pytest.approx(min(max(moved / u.goal_amount(), 0.0), 1.0), abs=0.02), \
                (name, moved, u.goal_amount(), res.summary())
        # the good support lets the part move much further relative to the base than no support
        assert outcomes["oracle"][1] > outcomes["none"][1] + 0.2, outcomes
    finally:
        env.close()
