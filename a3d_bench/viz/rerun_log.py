"""Episode recordings for Rerun (.rrd, viewer optional), sent with a default blueprint.

Blueprint (`default_blueprint`): the 3-D scene (clouds with the affordance heat map, p_op, the
support point and direction), the affordance before / after each interaction side by side, the
base displacement during each attempt as time series, and the status text; every 3-D space is
Z-up (RIGHT_HAND_Z_UP, as the simulator).

Timelines: `episode` (index in the run), `attempt`, and `op_time` (seconds into an attempt's
operation). Entities, per attempt:
    world/parts/<role>      point cloud of each part (base coloured by the method's per-point
                            scores as a heat map when it gives them, else by part)
    world/p_op              the operation point
    world/support/point     p_sp;  world/support/direction: arrow along d
    world/candidates        the method's best candidate points (if any)
    world/displacement      arrow from the base's start to end position over the attempt
    world/tool_arm          the tool arm's joint chain (base to TCP) as a line strip
    status                  text: assembly, outcome and displacement numbers
    views/<name>            the RGB views a method looked at (the llm method), with
    views/<name>/answer     the answered pixel on the view it named, and
    llm/answer              the answer text and what became of it
    metrics/translation_cm, metrics/rotation_deg, metrics/success   scalars, one per attempt
    affordance/after        the base cloud coloured by this attempt's scores (the map that chose it)
    affordance/before       the previous attempt's scores on the same cloud: the map before the
                            interaction whose outcome joined the context (cleared at attempt 0)
    displacement/attempt-K/translation_cm, .../rotation_deg, .../goal   per control step of the
                            operation of attempt K, on the `op_time` timeline
"""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from ..atomic import atomic_path

PART_COLORS = np.array([[70, 130, 220], [230, 150, 40], [120, 120, 120]], dtype=np.uint8)


def heat(scores: np.ndarray) -> np.ndarray:
    """Scores in [0, 1] -> uint8 RGB, blue (0) to red (1)."""
    s = np.clip(np.asarray(scores, dtype=np.float64), 0.0, 1.0)[:, None]
    lo, mid, hi = np.array([40, 60, 200]), np.array([240, 230, 60]), np.array([220, 30, 30])
    c = np.where(s < 0.5, lo + (mid - lo) * (s * 2), mid + (hi - mid) * (s * 2 - 1))
    return c.astype(np.uint8)


VIEW_NAMES = {"scene": "scene: affordance, p_op, support", "before": "affordance before the interaction",
              "after": "affordance after the interaction", "displacement": "base displacement during each attempt",
              "status": "status"}


def default_blueprint() -> rrb.Blueprint:
    """The layout a recording opens with (see the module docstring)."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(origin="world", name=VIEW_NAMES["scene"]),
                rrb.Horizontal(rrb.Spatial3DView(origin="affordance/before", name=VIEW_NAMES["before"]),
                               rrb.Spatial3DView(origin="affordance/after", name=VIEW_NAMES["after"])),
                row_shares=[2, 1]),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="displacement", name=VIEW_NAMES["displacement"]),
                rrb.TextLogView(origin="status", name=VIEW_NAMES["status"]),
                row_shares=[2, 1]),
            column_shares=[3, 2]),
        collapse_panels=True)


class RecordingError(RuntimeError):
    """A recording that cannot be written or merged (the files involved are kept and named)."""


def rerun_cli() -> str:
    """The `rerun` command installed with rerun-sdk (beside this interpreter, else on PATH)."""
    beside = Path(sys.executable).with_name("rerun")
    return str(beside) if beside.exists() else (shutil.which("rerun") or "rerun")


class EpisodeRecorder:
    """Writes one .rrd per run; call `attempt(...)` for every attempt of every episode.

    `append=True` (a resumed run) keeps what the file holds: the new episodes are written to a part
    file beside it and merged into it on `close` (`rerun rrd merge`, then an atomic replace), so the
    recording of a resumed run holds every episode, the first run's and the resumed ones. The
    recording id is derived from the file's path, so both parts are one recording."""

    def __init__(self, path: Path, app_id: str = "a3d-bench", append: bool = False):
        self.final = Path(path)
        self.final.parent.mkdir(parents=True, exist_ok=True)
        self.path = self.final
        if append and self.final.exists():
            self.path = self.final.with_name(self.final.name + ".resume-part.rrd")
        rec_id = hashlib.sha256(str(self.final.resolve()).encode()).hexdigest()[:32]
        self.rec = rr.RecordingStream(app_id, recording_id=rec_id)
        self.rec.save(str(self.path), default_blueprint=default_blueprint())
        for root in ("world", "affordance/before", "affordance/after"):
            self.rec.log(root, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self._previous: tuple[int, np.ndarray] | None = None  # (episode, scores) of the last attempt

    def attempt(self, episode_index: int, rec_attempt, assembly: str) -> None:
        r = self.rec
        r.set_time("episode", sequence=int(episode_index))
        r.set_time("attempt", sequence=int(rec_attempt.attempt))
        obs, dec, res = rec_attempt.observation, rec_attempt.decision, rec_attempt.result
        for k, name in enumerate(("base", "operated")[: len(obs.points)]):
            pts = obs.points[k]
            if k == 0 and dec.scores is not None and len(dec.scores) == len(pts):
                colors = heat(dec.scores)
            else:
                colors = np.repeat(PART_COLORS[k][None], len(pts), 0)
            r.log(f"world/parts/{name}", rr.Points3D(pts[:, :3], colors=colors, radii=0.003))
        chain = getattr(obs, "tool_arm", None)
        if chain is not None:
            r.log("world/tool_arm", rr.LineStrips3D([np.asarray(chain)], colors=[[200, 200, 200]], radii=0.01))
        r.log("world/p_op", rr.Points3D(obs.p_op[None], colors=[[255, 0, 255]], radii=0.012))
        action = getattr(dec, "action", None)
        if action is not None and hasattr(action, "point"):
            r.log("world/support/point", rr.Points3D(action.point[None], colors=[[0, 200, 0]], radii=0.012))
            r.log("world/support/direction", rr.Arrows3D(origins=action.point[None],
                                                         vectors=(0.12 * action.direction)[None],
                                                         colors=[[0, 200, 0]]))
        if dec.candidates is not None and len(dec.candidates):
            r.log("world/candidates", rr.Points3D(np.asarray(dec.candidates)[:, :3], colors=[[255, 255, 255]],
                                                  radii=0.006))
        self._method_record(getattr(dec, "record", None))
        t = np.asarray(res.m)[:, 3]
        r.log("world/displacement", rr.Arrows3D(origins=obs.p_op[None], vectors=t[None], colors=[[255, 40, 40]]))
        r.log("status", rr.TextLog(f"{assembly} attempt {rec_attempt.attempt}: {res.reason}, success={res.success}, "
                                   f"moved {res.max_translation * 100:.2f} cm / {res.max_rotation:.2f} deg, "
                                   f"goal {res.goal_completion:.2f}, reward {res.reward:.2f}"))
        r.log("metrics/translation_cm", rr.Scalars(res.max_translation * 100))
        r.log("metrics/rotation_deg", rr.Scalars(res.max_rotation))
        r.log("metrics/success", rr.Scalars(float(res.success)))
        self._affordance_comparison(episode_index, obs.points[0], dec.scores)
        self._displacement_trace(rec_attempt.attempt, getattr(res, "trace", None))

    def _affordance_comparison(self, episode_index: int, base: np.ndarray, scores) -> None:
        r = self.rec
        prev = self._previous
        if scores is None or len(scores) != len(base):
            self._previous = None
            return
        r.log("affordance/after", rr.Points3D(base[:, :3], colors=heat(scores), radii=0.003))
        if prev is not None and prev[0] == episode_index and len(prev[1]) == len(base):
            r.log("affordance/before", rr.Points3D(base[:, :3], colors=heat(prev[1]), radii=0.003))
        else:
            r.log("affordance/before", rr.Clear(recursive=False))
        self._previous = (episode_index, np.asarray(scores))

    def _displacement_trace(self, attempt: int, trace) -> None:
        if trace is None or len(trace) == 0:
            return
        r = self.rec
        path = f"displacement/attempt-{int(attempt)}"
        for t, translation, rotation, goal in np.asarray(trace):
            r.set_time("op_time", duration=float(t))
            r.log(f"{path}/translation_cm", rr.Scalars(100 * translation))
            r.log(f"{path}/rotation_deg", rr.Scalars(rotation))
            r.log(f"{path}/goal", rr.Scalars(goal))
        r.reset_time()

    def _method_record(self, record: dict | None) -> None:
        if not record:
            return
        names = list(record.get("images", {}))
        for name, rgb in record.get("images", {}).items():
            self.rec.log(f"views/{name}", rr.Image(rgb))
        pixel = record.get("pixel")
        if pixel is not None and 0 <= pixel[0] < len(names):
            self.rec.log(f"views/{names[pixel[0]]}/answer", rr.Points2D([[pixel[2], pixel[1]]], colors=[[0, 255, 0]],
                                                                        radii=6.0))
        if "answer" in record:
            self.rec.log("llm/answer", rr.TextLog(f"answer {record.get('answer')!r} -> pixel {pixel}, "
                                                  f"{record.get('reason') or 'mapped to a base point'}"))

    def close(self) -> None:
        self.rec.flush()
        self.rec.disconnect()
        if self.path != self.final:
            self._merge()

    def _merge(self) -> None:
        with atomic_path(self.final) as tmp:
            r = subprocess.run([rerun_cli(), "rrd", "merge", str(self.final), str(self.path), "-o", str(tmp)],
                               capture_output=True, text=True, env={**os.environ, "RERUN_ANALYTICS": "0"})
            if r.returncode != 0 or not tmp.exists():
                raise RecordingError(f"could not merge the resumed episodes' recording {self.path} into "
                                     f"{self.final} (both kept): {r.stderr.strip()[-500:]}")
        self.path.unlink()
