"""Episode recordings for Rerun (.rrd, viewer optional).

Timelines: `episode` (index in the run) and `attempt`. Entities, per attempt:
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
    metrics/translation_cm, metrics/rotation_deg, metrics/success   scalars
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

PART_COLORS = np.array([[70, 130, 220], [230, 150, 40], [120, 120, 120]], dtype=np.uint8)


def heat(scores: np.ndarray) -> np.ndarray:
    """Scores in [0, 1] -> uint8 RGB, blue (0) to red (1)."""
    s = np.clip(np.asarray(scores, dtype=np.float64), 0.0, 1.0)[:, None]
    lo, mid, hi = np.array([40, 60, 200]), np.array([240, 230, 60]), np.array([220, 30, 30])
    c = np.where(s < 0.5, lo + (mid - lo) * (s * 2), mid + (hi - mid) * (s * 2 - 1))
    return c.astype(np.uint8)


class EpisodeRecorder:
    """Writes one .rrd per run; call `attempt(...)` for every attempt of every episode."""

    def __init__(self, path: Path, app_id: str = "a3d-bench"):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.rec = rr.RecordingStream(app_id)
        self.rec.save(str(self.path))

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
