"""How good the motion field's frame is: A3D's motion field takes an earlier attempt's rotation about
the base's observed cloud centroid (the clouds are centred there), while the stored motion is that of
the base's origin. On attempt-1 rows of a dataset (the context is attempt 0's motion; the origin at
attempt 0 comes from resetting the env at the episode's seed), the sign of d . v(sp) with the motion
about the centroid vs the exact one about the origin, where |d . v| > 2 mm, and the relative error
of v.

    .venv/bin/python probes/probe_motion_frame.py TASK DATASET/data.h5 [ROWS=120]
"""
import sys
import h5py, numpy as np
from scipy.spatial.transform import Rotation
from a3d_bench.eval.runner import make_env
task, path = sys.argv[1], sys.argv[2]
n = int(sys.argv[3]) if len(sys.argv) > 3 else 120
f = h5py.File(path, "r")
att, ep = f["attempt"][:], f["episode_id"][:]
seeds = f["episode_seed"][:]
idx1 = np.flatnonzero((att == 1) & f["has_support"][:])
rng = np.random.default_rng(0)
idx1 = np.sort(rng.choice(idx1, min(n, len(idx1)), replace=False))
# the attempt-0 row of the same episode (rows of an episode are consecutive)
env = make_env(task, "train"); u = env.unwrapped
agree, big, err_rel = 0, 0, []
for j in idx1:
    j0 = j - 1
    assert ep[j0] == ep[j] and att[j0] == 0
    env.reset(seed=int(seeds[j]))
    o0 = u.base_pose()[:3]
    t, w = f["motion"][j0][:3], f["motion"][j0][3:]
    pts = f["points"][j, 0]; pts = pts[np.abs(pts[:, :3]).sum(1) > 0, :3]
    c1 = pts.mean(0)
    sp, d = f["support_point"][j], f["support_direction"][j]
    R = Rotation.from_rotvec(w).as_matrix()
    v_exact = t + (R - np.eye(3)) @ (sp - o0)
    v_c = t + np.cross(w, sp - c1)
    a, b = d @ v_exact, d @ v_c
    err_rel.append(np.linalg.norm(v_c - v_exact) / max(np.linalg.norm(v_exact), 1e-9))
    if abs(a) > 0.002:  # > 2 mm along d: rows where the sign says something
        big += 1
        agree += np.sign(a) == np.sign(b)
env.close()
print(f"{task}: {len(idx1)} attempt-1 rows; |d.v| > 2 mm on {big}; sign agreement {agree}/{big} = {agree / max(big, 1):.1%}; "
      f"|v_c - v| / |v| median {np.median(err_rel):.2f}")
