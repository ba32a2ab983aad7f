"""Which face of the base a push / pull A3D checkpoint supports, against what its dataset holds
(docs/results.md, "A3D on push"):

- data: success by the face at each row's support point (top: n_z > 0.8; back / front: the normal
  along / against the operation's direction within 0.8; other) and by whether the direction lies
  within 60 deg of the operation's direction (cos > 0.5);
- decisions: on the dataset's last `--rows` first attempts, the face of the checkpoint's own choice
  (`model.decide` on the row's observation);
- critics: the score of those choices and of the rows' own supports (successes, failures) under the
  checkpoint's critic and, with `--critic OTHER`, another checkpoint's.

Usage: python probes/probe_support_faces.py CHECKPOINT DATASET [--rows 120] [--critic OTHER]
       [--cache RUN_DIR]
"""
from __future__ import annotations

import argparse
import json

import h5py
import numpy as np
import torch

from dataset_rows import base_clouds

from a3d_bench.models.inputs import index_inputs
from a3d_bench.models.checkpoint import load_model
from a3d_bench.training.prepared import prepare

FACES = ("top", "back", "front", "other")


def faces(normals: np.ndarray, op_dir: np.ndarray) -> np.ndarray:
    """(N, 3) normals at support points, (N, 3) operation directions -> face names."""
    along = (normals * op_dir).sum(-1)
    return np.select([normals[:, 2] > 0.8, along > 0.8, along < -0.8], ["top", "back", "front"], "other")


def data_table(h5: h5py.File, chunk: int = 500) -> list[dict]:
    success, op_dir = h5["success"][:], h5["op_direction"][:]
    sp, sd = h5["support_point"][:], h5["support_direction"][:]
    normal = np.empty_like(sp)
    for rows, base in base_clouds(h5, chunk):  # the normal of the base point nearest each support point
        nearest = np.linalg.norm(base[:, :, :3] - sp[rows, None], axis=-1).argmin(-1)
        normal[rows] = base[np.arange(len(base)), nearest, 3:6]
    face = faces(normal, op_dir)
    toward = (sd * op_dir).sum(-1) > 0.5
    out = []
    for f in FACES:
        for t in (True, False):
            sel = (face == f) & (toward == t)
            out.append({"face": f, "direction_toward_operation": bool(t), "rows": int(sel.sum()),
                        "success": float(success[sel].mean()) if sel.any() else None})
    return out


@torch.no_grad()
def decisions(model, critics: dict, data, h5: h5py.File, rows: int, seed: int) -> dict:
    first = np.nonzero(h5["attempt"][:] == 0)[0][-rows:]
    op_dir, success = h5["op_direction"][:], h5["success"][:]
    chosen, scores = [], {name: {"choice": [], "data_success": [], "data_failure": []} for name in critics}
    for r in first.tolist():
        x = index_inputs(data.inputs, [r])
        out = model.decide(x, generator=torch.Generator().manual_seed(seed))
        chosen.append(x["points"][0, int(out["point_idx"][0]), 3:6].numpy())
        for name, critic in critics.items():
            s = critic.scoring.scene(x)
            scores[name]["choice"].append(float(critic.scoring.score(s, out["point_idx"][:, None],
                                                                     out["direction"][:, None])[0, 0]))
            own = float(critic.scoring.score(s, x["sp_idx"][:, None], x["direction"][:, None])[0, 0])
            scores[name]["data_success" if success[r] else "data_failure"].append(own)
    face = faces(np.stack(chosen), op_dir[first])
    return {"rows": len(first), "faces_of_the_choices": {f: int((face == f).sum()) for f in FACES},
            "critic_mean_score": {n: {k: float(np.mean(v)) if v else None for k, v in d.items()}
                                  for n, d in scores.items()}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("checkpoint")
    ap.add_argument("dataset")
    ap.add_argument("--rows", type=int, default=120)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--critic", help="another checkpoint whose critic scores the same choices")
    ap.add_argument("--cache", help="folder of prepared inputs (a training run's folder reuses its cache)")
    args = ap.parse_args()
    torch.set_num_threads(1)
    model, _ = load_model(args.checkpoint, allow_other_benchmark=True)
    if model.cfg.task not in ("push", "pull"):
        ap.error(f"the faces are those of push / pull; {args.checkpoint} is for {model.cfg.task!r}")
    critics = {"checkpoint": model}
    if args.critic:
        critics["other"] = load_model(args.critic, task=model.cfg.task, allow_other_benchmark=True)[0]
    data = prepare(args.dataset, model.cfg, cache_dir=args.cache, progress=False)
    with h5py.File(f"{data.dataset['path']}/data.h5", "r") as h5:
        report = {"checkpoint": args.checkpoint, "dataset": f"{data.dataset['name']} {data.dataset['version']}",
                  "data": data_table(h5), "decisions": decisions(model, critics, data, h5, args.rows, args.seed)}
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
