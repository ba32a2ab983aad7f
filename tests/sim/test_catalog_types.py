"""Catalog 2.0's furniture in its tasks on real physics (CPU), one test per type of the train and
validation tiers that a method runs on here (the test tier's types are checked from geometry only,
tests/sim/test_catalog_tiers.py: no method runs on the locked tier outside a final run): without
support the base moves; the heuristic (a good geometric support) succeeds on at least one of a few
episodes."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from a3d_bench.eval.protocol import run_episode
from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method

NEW = [  # (task, split, furniture type, assemblies or None for all of the type)
    ("push", "validation", "dresser", ["dresser-v00-s2", "dresser-v01-s0"]),
    ("push", "validation", "wardrobe", None),
    ("pull", "validation", "nightstand", None),
    ("pull", "validation", "peg_block", None),
    ("push", "train", "drawer", ["drawer-v00", "drawer-v05", "drawer-v10"]),
    ("pull", "train", "drawer", ["drawer-v01", "drawer-v07", "drawer-v13"]),
    ("pickup", "train", "basket", ["basket-v00", "basket-v05", "basket-v10"]),
    ("pickup", "validation", "crate", ["crate-v00", "crate-v03", "crate-v06"]),
]


@pytest.mark.parametrize("task, split, ftype, ids", NEW, ids=[f"{t}-{f}-{s}" for t, s, f, _ in NEW])
def test_new_furniture_works_in_its_task(catalog, task, split, ftype, ids):
    ids = ids or [a.id for a in catalog.split_assemblies(task, split) if a.furniture_type == ftype]
    env = make_env(task, split, assemblies=ids)
    try:
        u = env.unwrapped
        none = [run_episode(env, make_method("none"), s) for s in (0, 1)]
        for rec in none:
            first = rec.attempts[0].result
            assert not rec.success and first.reason == "displaced", (rec.assembly, first.reason)
            assert first.max_translation > u.cfg.max_translation or first.max_rotation > u.cfg.max_rotation
        good = [run_episode(env, make_method("heuristic"), s) for s in (0, 1, 2)]
        assert {r.furniture_type for r in good} == {ftype}
        assert any(r.success for r in good), [(r.assembly, [a.result.reason for a in r.attempts]) for r in good]
    finally:
        env.close()


def test_contact_sheet_tiles_show_their_part_alone(catalog, tmp_path):
    """Each tile is its own part with the neighbours hidden: a part rendered among neighbours is the
    same image as the part rendered as the only part in the scene; tiles are not blank."""
    from a3d_bench.envs.contact_sheet import contact_sheet, render_parts

    ids = ["drawer-v00-body", "basket-v00-body", "wardrobe-v00-frame"]
    among = render_parts(catalog, ids, size=64)
    alone = render_parts(catalog, ids[:1], size=64)[0]
    assert np.abs(among[0].astype(int) - alone.astype(int)).max() <= 2
    table = among[0][0, 0].astype(int)  # a corner pixel: the table top
    for img in among:
        differs = np.abs(img.astype(int) - table).sum(axis=2) > 30
        assert 0.05 < differs.mean() < 0.9  # the part fills part of the tile
    assert np.abs(among[0].astype(int) - among[1].astype(int)).mean() > 5
    out = contact_sheet(catalog, tmp_path / "sheet.png", size=48)
    sheet = np.asarray(Image.open(out).convert("L"))
    assert sheet.shape[1] == 12 * 48 and sheet.std() > 10
