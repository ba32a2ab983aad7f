"""For seeded pick-up episodes (catalog 2.0, train or validation, a chosen hand and load mass range),
run 16 rim supports spread round the rim from the same start: how many lift the object (whether an
oracle over this candidate set could succeed, and how much of the rim does) and whether the
heuristic's first support does. Groundwork for pick-up 1.0's load (issue 54 item 4).

    .venv/bin/python probes/probe_pickup_rim_sweep.py SPLIT HAND FIRST_SEED STOP_SEED LOAD_MIN LOAD_MAX
    .venv/bin/python probes/probe_pickup_rim_sweep.py train franka 0 8 1.5 3.5
"""
import json
import sys

import numpy as np

from a3d_bench.eval.locked_tier import exit_if_test_tier
from a3d_bench.methods import make_method
from a3d_bench.methods.base import protocol_action
from a3d_bench.methods.oracle import rim_outline
from a3d_bench.parts.catalog import Catalog, PUBLISHED_ROOTS
from a3d_bench.sim.hands import HANDS
from a3d_bench.tasks.make import make_env
split, hand, lo, hi, mmin, mmax = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
exit_if_test_tier(split, "the rim sweep")
cat = Catalog.load(PUBLISHED_ROOTS["2.0.0"])
env = make_env("pickup", split, {"max_attempts": 1}, catalog=cat, support_hand=HANDS[hand])
u = env.unwrapped
heur = make_method("heuristic"); heur.bind("pickup")
for seed in range(lo, hi):
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    h = dict(u.hidden); h["load_mass"] = float(rng.uniform(mmin, mmax)); u.set_hidden(h)
    snap = u.snapshot()
    pts = obs.points[0] if obs.points.ndim == 3 else obs.points
    rim = pts[rim_outline(pts[:, :3])]
    ang = np.arctan2(rim[:, 1] - rim[:, 1].mean(), rim[:, 0] - rim[:, 0].mean())
    pick = [int(np.argmin(np.abs((ang - a + np.pi) % (2 * np.pi) - np.pi))) for a in np.linspace(-np.pi, np.pi, 16, endpoint=False)]
    ok = []
    for i in pick:
        r = u.run_attempt(protocol_action(obs, rim[i, :3], np.array([0.0, 0.0, 1.0]))); u.restore(snap)
        ok.append(bool(r.success))
    heur.reset(seed); r = u.run_attempt(heur.act(obs, [], env=None).action); u.restore(snap)
    total = u.catalog.part(u.active.spec.base_part).mass + h["load_mass"]
    print(json.dumps({"seed": seed, "assembly": info["assembly"], "hand": hand, "load_kg": round(h["load_mass"], 2),
                      "total_kg": round(total, 2), "rim_ok": sum(ok), "rim_n": len(ok), "heuristic": bool(r.success)}), flush=True)
env.close()
