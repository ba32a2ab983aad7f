"""Pick-up's hidden load (benchmark 1.0, the Franka Hand): where the load sits decides where the
support must grasp,
and a failed lift shows which side it is on (issue 38). Real physics on one basket with the load
set by hand: off the centre line (tool grasp -> object centre) on one side, then the other."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.eval.runner import make_env
from a3d_bench.geometry import tilt_direction
from a3d_bench.methods.base import protocol_action
from a3d_bench.methods.heuristic import UP

ASSEMBLY, SEED, LOAD = "basket-v08", 5, 2.0  # LOAD: kg, within the prior (defaults.LOAD_MASS)


def _rim_point(obs, target_xy) -> np.ndarray:
    """The top-rim point of the cloud nearest a horizontal target."""
    pts = obs.base_points[:, :3].astype(np.float64)
    z = pts[:, 2]
    top = pts[z >= z.min() + 0.9 * (z.max() - z.min())]
    return top[int(np.argmin(np.linalg.norm(top[:, :2] - target_xy, axis=1)))]


@pytest.fixture(scope="module")
def lifts():
    """Lift outcomes of three (load side, support) pairs from one episode's start."""
    env = make_env("pickup", "train", assemblies=[ASSEMBLY])
    u = env.unwrapped
    obs, _ = env.reset(seed=SEED)
    lo, hi = u.catalog.part(u.active.spec.base_part).bounds()
    half = (hi - lo) / 2
    centre = (lo + hi) / 2
    anchor = np.asarray(u.active.spec.coupling.anchor)  # the tool's grasp on the +x wall
    snap = u.snapshot()
    out = {}
    mass = u._nominal_mass[0]
    for side, angle in ((1, 90.0), (-1, 270.0)):
        # the loaded object's centre of mass: the load (LOAD kg at 0.8 of the half-width) and the object
        com = centre + np.array([0.0, side * 0.8 * half[1], 0.0]) * LOAD / (mass + LOAD)
        # the line from the tool's grasp through it meets the rim on the +-y wall
        t = (side * half[1] - anchor[1]) / (com[1] - anchor[1])
        through_load = anchor + t * (com - anchor)
        far_middle = np.array([lo[0], centre[1], hi[2]])
        for name, target in (("through_centre", far_middle), ("through_load", through_load)):
            u.set_hidden({**u.hidden, "load_mass": LOAD, "load_offset": 0.8, "load_angle": angle, "friction_scale": 1.0})
            p = _rim_point(obs, u.world_from_base(target)[:2])
            res = u.run_attempt(protocol_action(obs, p, UP))
            out[side, name] = (res, p, u.world_from_base(com)[:2], np.asarray(obs.p_op)[:2])
            u.restore(snap)
    env.close()
    return out


def test_the_support_must_grasp_on_the_line_through_the_load(lifts):
    for side in (1, -1):
        centre_res = lifts[side, "through_centre"][0]
        load_res = lifts[side, "through_load"][0]
        assert centre_res.reason == "displaced" and centre_res.max_rotation > 8.0, (side, centre_res.summary())
        assert load_res.success, (side, load_res.summary())


def test_a_failed_lift_tilts_toward_the_loads_side_and_its_motion_shows_it(lifts):
    """The attempt's motion m is measured at the end of the lift (net of the tool's rise), so the
    tilt is in the interaction context; measured after the object is put back down (before 0.4)
    it was gone (0.26 deg on this lift, measured)."""
    downs = []
    for side in (1, -1):
        res, p_sp, load, p_op = lifts[side, "through_centre"]
        assert res.rotation > 6.0, res.summary()  # the tilt, in m itself
        line = (p_sp[:2] - p_op) / np.linalg.norm(p_sp[:2] - p_op)
        across = (load - p_op) - ((load - p_op) @ line) * line
        tilt = tilt_direction(res.motion[3:6])
        assert tilt @ across > 0, (side, tilt, across)  # leans toward the load's side of the grasp line
        downs.append(tilt)
    assert downs[0] @ downs[1] < 0  # the mirrored load tilts the other way
