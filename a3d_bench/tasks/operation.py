"""Step 3 of an attempt, a mixin of `A3DSupportEnv` (tasks/base_env.py): the operation loop that
drives the operated part while tracking the base's motion, and the hooks each task implements
(where the operated part starts, how one control step moves it, how progress is measured, what the
base's unwanted motion is). The loop stops at the goal, on a tool-arm contact with the support, or
as soon as the base passes a motion threshold ("displaced"), and records a per-step trace for
recordings."""
from __future__ import annotations

import numpy as np
import sapien

from ..geometry import pose_to_mat, rotation_angle_deg
from .attempt import AttemptResult


class OperationRun:
    """Needs from the env: active, cfg, scene, progress, op_speed, base_pose(), _follow_with_tool(),
    _tool_touches_support()."""

    def goal_amount(self) -> float:
        return self.active.spec.coupling.amount

    def _run_operation(self, res: AttemptResult, start: np.ndarray):
        cfg = self.cfg
        dt = 1.0 / cfg.sim_freq
        substeps = cfg.sim_freq // cfg.control_freq
        prev_yaw, yaw_acc = 0.0, 0.0
        t, t_max = 0.0, 2.0 * self.goal_amount() / self.op_speed + 1.0
        self._begin_operation()
        trace = []
        while self.progress < self.goal_amount() * (1 - 1e-6) and t < t_max:
            for _ in range(substeps):
                self._operation_step(dt)
                self.scene.step()
                t += dt
            self._follow_with_tool()
            self._control_step_done()
            if self._tool_touches_support():
                res.reason = "arm_collision"  # the tool arm stops on contact, as a real one would
                break
            self.progress = self._measure_progress()
            dp, rel = self._deviation(start, self.base_pose())
            y = float(np.degrees(np.arctan2(rel[1, 0], rel[0, 0])))
            yaw_acc += (y - prev_yaw + 180.0) % 360.0 - 180.0
            prev_yaw = y
            res.yaw = yaw_acc
            res.max_translation = max(res.max_translation, float(np.linalg.norm(dp)))
            res.max_rotation = max(res.max_rotation, rotation_angle_deg(rel), abs(yaw_acc))
            trace.append((t, float(np.linalg.norm(dp)), max(rotation_angle_deg(rel), abs(yaw_acc)),
                          min(self.progress / self.goal_amount(), 1.0)))
            if res.max_translation > cfg.max_translation or res.max_rotation > cfg.max_rotation:
                res.reason = "displaced"
                break
        self._end_operation()
        res.sim_time = t
        res.trace = np.asarray(trace, dtype=float).reshape(-1, 4)

    # hooks for the tasks
    def _deviation(self, start: np.ndarray, cur: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The base's unwanted motion since `start`: (3,) translation, (3, 3) rotation (start frame)."""
        T0, T1 = pose_to_mat(start), pose_to_mat(cur)
        return T1[:3, 3] - T0[:3, 3], T0[:3, :3].T @ T1[:3, :3]

    def _init_operation(self):
        """Put the operated part at its start relative to the current base pose (e.g. the drawer
        open for push); called at reset and before every attempt."""
        a = self.active
        if a.operated is not None:
            b = self.base_pose()
            a.operated.set_pose(sapien.Pose(p=b[:3], q=b[3:]) * sapien.Pose(p=list(self._operated_start_local())))

    def _operated_start_local(self) -> np.ndarray:
        return np.asarray(self.active.spec.operated_pos)

    def _begin_operation(self):
        pass

    def _operation_step(self, dt: float):
        raise NotImplementedError

    def _measure_progress(self) -> float:
        raise NotImplementedError

    def _end_operation(self):
        pass

    def _back_off(self):
        pass
