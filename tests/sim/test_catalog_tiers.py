"""Catalog 2.0.0 (benchmark 1.0): three tiers per task, variants drawn from declared ranges with a seed,
the published catalog is seed 0, and a run records the catalog it used and refuses to mix two."""
from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from a3d_bench.cli import app
from a3d_bench.parts.catalog import CATALOG_ENV, PUBLISHED_ROOTS, Catalog, build_catalog, tier_table
from a3d_bench.parts.editions import CATALOG_2_0, get_edition
from a3d_bench.parts.furniture import get_furniture_type
from a3d_bench.parts.spec import CatalogError


@pytest.fixture(scope="module")
def published():
    return Catalog.load(PUBLISHED_ROOTS["2.0.0"])


def test_published_catalog_2_is_seed_0_and_its_files_match(published):
    assert published.catalog_version == "2.0.0" and published.variant_seed == 0
    assert published.verify() == []


def test_tier_sizes_meet_benchmark_1_0(published):
    """Per task: test >= 30 assemblies over >= 3 types, validation >= 15 over >= 2, train >= 15;
    the three tiers share no furniture type."""
    rows = {(r["task"], r["tier"]): r for r in tier_table(published)}
    for task in ("screw", "push", "pull", "pickup"):
        train, val, test = (rows[(task, t)] for t in ("train", "validation", "test"))
        assert train["assemblies"] >= 15, (task, train)
        assert val["assemblies"] >= 15 and sum(n > 0 for n in val["types"].values()) >= 2, (task, val)
        assert test["assemblies"] >= 30 and sum(n > 0 for n in test["types"].values()) >= 3, (task, test)
        types = [set(published.splits[task][t]) for t in ("train", "validation", "test")]
        assert not (types[0] & types[1] or types[0] & types[2] or types[1] & types[2]), task


def test_each_assembly_records_its_tier(published):
    doc = json.loads((published.root / "catalog.json").read_text())
    assert all(a["tier"] == published.tier(a["id"]) for a in doc["assemblies"])
    assert {a["tier"] for a in doc["assemblies"]} == {"train", "validation", "test"}


def test_pickup_keeps_no_solid_body(published):
    """Box and cask (solid bodies no 80 mm hand can pinch) are not in catalog 2's pick-up."""
    types = {t for ts in published.splits["pickup"].values() for t in ts}
    assert not types & {"box", "cask"}


def test_same_seed_same_bytes_other_seed_other_parts_in_the_same_ranges(tmp_path, published):
    a, b = tmp_path / "a", tmp_path / "b"
    build_catalog(a, "2.0.0", variant_seed=7)
    build_catalog(b, "2.0.0", variant_seed=7)
    files = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert all((a / f).read_bytes() == (b / f).read_bytes() for f in files)
    seven = Catalog.load(a)
    assert seven.variant_seed == 7 and seven.splits == published.splits
    for task in ("screw", "push", "pull", "pickup"):
        assert seven.task_digest(task) != published.task_digest(task)
    changed = checked = 0
    for pid, part in seven.parts.items():
        ftype = get_furniture_type(part.furniture_type)
        changed += pid not in published.parts or published.parts[pid].primitives != part.primitives
        if not set(ftype.schema) <= set(part.params):  # operated parts carry only a few of the variant's
            continue
        checked += 1
        for k, param in ftype.schema.items():
            v = part.params[k]
            if param.choices is not None:
                assert v in param.choices, (pid, k, v)
            else:
                lo, hi = param.draw if param.draw is not None else (param.lo, param.hi)
                assert lo - 1e-9 <= v <= hi + 1e-9, (pid, k, v, (lo, hi))
    assert checked >= 100
    assert changed == len(seven.parts)


def test_a_rebuild_with_another_seed_leaves_no_stale_files(tmp_path):
    build_catalog(tmp_path, "2.0.0", variant_seed=1)
    build_catalog(tmp_path, "2.0.0", variant_seed=2)
    assert Catalog.load(tmp_path).verify() == []
    owned = {f for fs in Catalog.load(tmp_path).files.values() for f in fs}
    on_disk = {str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*.obj")}
    assert on_disk == owned


def test_bad_catalog_requests_are_refused(tmp_path):
    with pytest.raises(CatalogError, match="listed variants"):
        build_catalog(tmp_path / "x", "1.1.0", variant_seed=3)
    with pytest.raises(CatalogError, match="unknown catalog version '3.0'.*1.1.0, 2.0.0"):
        get_edition("3.0")
    build_catalog(tmp_path / "old", "1.1.0")
    with pytest.raises(CatalogError, match="holds catalog 1.1.0"):
        build_catalog(tmp_path / "old", "2.0.0")


def test_edition_rejects_a_type_in_two_tiers():
    tiers = {k: {t: tuple(v) for t, v in d.items()} for k, d in CATALOG_2_0.splits().items()}
    tiers["screw"]["test"] = tiers["screw"]["test"] + ("desk",)
    with pytest.raises(CatalogError, match="desk is in both train and test"):
        type(CATALOG_2_0)("x", "1.1", tiers, CATALOG_2_0.draws, 0)


def test_cli_builds_lists_and_selects_a_catalog(tmp_path, monkeypatch):
    monkeypatch.setenv(CATALOG_ENV, "")  # restored (unset) after the test: --catalog sets it
    runner = CliRunner()
    out = tmp_path / "seed5"
    r = runner.invoke(app, ["assets", "build", "--catalog-version", "2.0.0", "--variant-seed", "5", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "catalog 2.0.0, variant seed 5" in r.output
    r = runner.invoke(app, ["--catalog", str(out), "assets", "list", "--type", "bench"])
    assert r.exit_code == 0, r.output
    assert "catalog 2.0.0 (variant seed 5): tiers" in r.output
    assert "screw   test" in r.output and "bench-v00-seat" in r.output and " test " in r.output
    r = runner.invoke(app, ["--catalog", str(tmp_path / "nowhere"), "assets", "list"])
    assert r.exit_code == 2 and "no catalog at" in r.output


def test_the_catalog_page_shows_the_published_tiers(published):
    from pathlib import Path

    from a3d_bench.parts.catalog import tier_markdown

    doc = (Path(__file__).resolve().parents[2] / "docs" / "catalog.md").read_text()
    assert tier_markdown(published) in doc, "docs/catalog.md's tier table differs: paste `a3d-bench assets tiers " \
                                            "--markdown --root assets/catalogs/2.0.0` between its markers"


NEW_IN_2 = sorted(set(CATALOG_2_0.types()) - set(get_edition("1.1.0").types()))


@pytest.mark.parametrize("ftype", NEW_IN_2)
def test_new_types_parts_come_to_rest(published, ftype):
    """Every part of the types catalog 2 adds loads into a ManiSkill scene and comes to rest
    (the settle measurement itself is shown to move with a dropped part in test_part_physics.py)."""
    from a3d_bench.envs.part_drop import settle

    ids = sorted(p for p, s in published.parts.items() if s.furniture_type == ftype)
    assert ids
    for pid, (dt, dr) in settle(ids, published, settle_s=2.0, measure_s=1.0).items():
        assert dt < 1e-3 and dr < 1.0, f"{pid} still moving after settling: {dt * 1000:.2f} mm, {dr:.2f} deg"


def test_moving_parts_clear_their_bodies_along_the_whole_travel(published):
    """No operated part of a catalog 2 rail assembly overlaps its base, closed, open or between
    (convex primitives, separating-axis test in the plane, intervals in z): 4 mm clearances."""
    import numpy as np

    def shape(q, off):
        c = np.asarray(q.pos) + off
        if q.kind == "box":
            a, b, h = q.size
            poly = np.array([[c[0] - a, c[1] - b], [c[0] + a, c[1] - b], [c[0] + a, c[1] + b], [c[0] - a, c[1] + b]])
        elif q.kind in ("cylinder", "sphere"):
            r, h = q.size[0], q.size[-1]
            t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
            poly = np.c_[c[0] + r * np.cos(t), c[1] + r * np.sin(t)]
        else:
            h = q.size[0]
            poly = np.asarray(q.polygon) + off[:2]
        return poly, (c[2] - h, c[2] + h)

    def penetration(p, q):
        best = np.inf
        for poly in (p, q):
            for i in range(len(poly)):
                e = poly[(i + 1) % len(poly)] - poly[i]
                n = np.array([-e[1], e[0]]) / np.linalg.norm(e)
                a, b = p @ n, q @ n
                best = min(best, a.max() - b.min(), b.max() - a.min())
        return best

    checked = 0
    for a in published.assemblies.values():
        if a.coupling.kind != "rail" or a.furniture_type not in NEW_IN_2:
            continue
        base = [shape(q, np.zeros(3)) for q in published.part(a.base_part).primitives]
        for k in np.linspace(0.0, 1.0, 6):
            off = np.asarray(a.operated_pos) + k * a.coupling.amount * np.asarray(a.coupling.axis)
            for q in published.part(a.operated_part).primitives:
                poly, (z0, z1) = shape(q, off)
                for bpoly, (b0, b1) in base:
                    if min(z1, b1) - max(z0, b0) > 0:
                        assert penetration(poly, bpoly) < 5e-4, (a.id, k)
        checked += 1
    assert checked >= 40


def test_a_run_records_its_catalog_and_refuses_to_continue_on_another(tmp_path):
    """A cell made on one catalog (here: fresh variants, seed 3) records its version, variant seed
    and digest; resuming it on another catalog (the published seed 0) is refused, naming the field;
    the cell is left as it was."""
    from a3d_bench.eval.results_store import ResultsError
    from a3d_bench.eval.runner import EvalConfig, evaluate

    fresh = tmp_path / "catalog-3"
    build_catalog(fresh, "2.0.0", variant_seed=3)
    mine, published = Catalog.load(fresh), Catalog.load(PUBLISHED_ROOTS["2.0.0"])
    cfg = EvalConfig("push", "none", "validation", episodes=1, rounds=1, seed=5)
    out = tmp_path / "cell"
    evaluate(cfg, out=out, progress=False, catalog=mine)
    config = json.loads((out / "config.json").read_text())
    ident = config["identity"]
    assert ident["catalog_version"] == "2.0.0" and ident["catalog_digest"] == mine.task_digest("push")
    assert config["catalog_variant_seed"] == 3
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    with pytest.raises(ResultsError, match="catalog_digest"):
        evaluate(cfg, out=out, progress=False, catalog=published, resume=True)
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
