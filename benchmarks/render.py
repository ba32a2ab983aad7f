"""Where an observation's time goes: rendering the 4 cameras, reading their textures, fusing the
cloud and farthest-point sampling, at 128x128 (the default) and the paper's 1280x720, with the
stock robot meshes (robot_mesh_detail=1.0) and the decimated ones (the default 0.1).

Per setting, over `--repeats` observations of one screw episode (after one warm-up render):

    render ms   update_render + take_picture of 4 cameras + waiting for the first texture
    read ms     the three textures (Position, Normal, Segmentation) of 4 cameras as numpy
    fuse ms     world-frame cloud per part + farthest-point order (both parts)
    total ms    observe() as the tasks call it

    .venv/bin/python benchmarks/render.py [--repeats 10]
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from a3d_bench.eval.runner import make_env
from a3d_bench.tasks.observation import fuse_camera_points

TEXTURES = ("Position", "Normal", "Segmentation")


def measure(width: int, height: int, detail: float, repeats: int) -> dict:
    env = make_env("screw", "train", {"camera_width": width, "camera_height": height, "robot_mesh_detail": detail})
    u = env.unwrapped
    env.reset(seed=1)
    cams = list(u._sensors.values())
    t = {"render": [], "read": [], "fuse": [], "total": []}
    for i in range(repeats):
        t0 = time.perf_counter()
        u.scene.update_render()
        for c in cams:
            c.capture()
        rcs = [c.camera._render_cameras[0] for c in cams]
        rcs[0].get_picture("Position")  # waits for the render to finish
        t1 = time.perf_counter()
        frames = []
        for c, rc in zip(cams, rcs):
            pos, nrm, seg = (rc.get_picture(n) for n in TEXTURES)
            frames.append({"position": pos[..., :3], "normal": nrm[..., :3], "segmentation": seg[..., 1],
                           "cam2world": c.camera.get_model_matrix()[0].numpy()})
        t2 = time.perf_counter()
        ids = [int(p.per_scene_id[0]) for p in (u.active.base, u.active.operated)]
        fuse_camera_points(frames, ids, u.cfg.points_per_part, i)
        t3 = time.perf_counter()
        u.observe()
        t4 = time.perf_counter()
        for k, v in zip(t, (t1 - t0, t2 - t1, t3 - t2, t4 - t3)):
            t[k].append(v * 1000)
    env.close()
    return {"width": width, "height": height, "robot_mesh_detail": detail,
            **{f"{k}_ms": float(np.median(v)) for k, v in t.items()}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=10)
    args = ap.parse_args()
    print(f"{'camera':>9s} {'mesh detail':>11s} {'render ms':>9s} {'read ms':>8s} {'fuse ms':>8s} {'total ms':>9s}")
    rows = []
    for w, h in ((128, 128), (1280, 720)):
        for detail in (1.0, 0.1):
            r = measure(w, h, detail, args.repeats)
            rows.append(r)
            print(f"{w:>4d}x{h:<4d} {detail:11.1f} {r['render_ms']:9.1f} {r['read_ms']:8.1f} {r['fuse_ms']:8.1f} "
                  f"{r['total_ms']:9.1f}", flush=True)
    for r in rows:
        print(json.dumps(r))


if __name__ == "__main__":
    main()
