"""The part catalog: counts, tiers, determinism, hash verification and input validation (the default
catalog 2.0.0; catalog 1.1.0, benchmark 0.3/0.4's, where a test is about its history)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from a3d_bench.cli import app
from a3d_bench.digest import sha256_file
from a3d_bench.parts.catalog import PUBLISHED_ROOTS, SPLITS, Catalog, build_catalog
from a3d_bench.parts.furniture import furniture_types, get_furniture_type
from a3d_bench.parts.spec import CatalogError


@pytest.fixture(scope="module")
def catalog_1_1() -> Catalog:
    return Catalog.load(PUBLISHED_ROOTS["1.1.0"])


def test_the_default_is_catalog_2(catalog):
    assert catalog.catalog_version == "2.0.0" and catalog.variant_seed == 0


def test_counts_and_roles(catalog):
    assert len(catalog.parts) >= 50
    assert len(catalog.furniture_types()) >= 8
    for need in ("desk", "square_table", "round_table", "stool", "chair", "lamp", "drawer", "cabinet",
                 "dresser", "wardrobe", "peg_block", "basket", "bucket", "crate", "bench", "corner_cabinet", "pan"):
        assert need in catalog.furniture_types()
    assert not {"box", "cask"} & set(catalog.furniture_types())  # solid bodies no hand can pinch
    roles = {p.role for p in catalog.parts.values()}
    assert roles == {"base", "operated"}
    for a in catalog.assemblies.values():
        assert catalog.part(a.base_part).role == "base"
        if a.operated_part is not None:
            assert catalog.part(a.operated_part).role == "operated"
        assert catalog.part(a.base_part).mass > 0


def test_every_task_has_train_and_test_and_splits_are_disjoint(catalog):
    for task in SPLITS:
        train = catalog.split_assemblies(task, "train")
        test = catalog.split_assemblies(task, "test")
        assert train and test, task
        assert not {a.furniture_type for a in train} & {a.furniture_type for a in test}
    assert {a.furniture_type for a in catalog.split_assemblies("screw", "train")} == {"desk"}
    assert {a.furniture_type for a in catalog.split_assemblies("pickup", "train")} == {"basket"}


def test_every_task_has_enough_train_variants_and_unseen_test_types(catalog):
    """Catalog 2.0: >= 15 training assemblies per task; validation >= 15 over >= 2 unseen types; test
    >= 30 over >= 3 types unseen in training and validation (issue 54 item 1)."""
    for task in SPLITS:
        train = catalog.split_assemblies(task, "train")
        assert len(train) >= 15, (task, len(train))
        val, test = catalog.split_assemblies(task, "validation"), catalog.split_assemblies(task, "test")
        val_types, test_types = {a.furniture_type for a in val}, {a.furniture_type for a in test}
        assert len(val) >= 15 and len(val_types) >= 2, (task, len(val), val_types)
        assert len(test) >= 30 and len(test_types) >= 3, (task, len(test), test_types)
        assert not val_types & test_types and not {a.furniture_type for a in train} & (val_types | test_types)


def test_training_variants_differ_in_shape_not_only_name(catalog):
    """Distinct geometry per training assembly: no two drawers or baskets share their primitives
    (base and operated part together: two drawers may share a body and differ in the handle)."""
    for ftype in ("drawer", "basket"):
        asms = [a for a in catalog.assemblies.values() if a.furniture_type == ftype]
        shapes = {tuple((q.kind, q.size, q.pos) for pid in (a.base_part, a.operated_part) if pid
                        for q in catalog.part(pid).primitives) for a in asms}
        assert len(shapes) == len(asms) >= 15, ftype
    assert len({len(catalog.part(a.base_part).primitives) for a in catalog.assemblies.values()
                if a.furniture_type == "basket"}) >= 3  # rims and dividers


def test_task_digest_tracks_task_content_only(catalog, catalog_1_1, built_catalog):
    """Catalog 1.1.0 left screw as in 1.0.0 (same digest) and changed the others; 2.0.0 changed all
    four; a geometry change to one push part changes push's digest and not screw's."""
    from a3d_bench.parts.catalog import CATALOG_HISTORY

    assert catalog_1_1.task_digest("screw") == CATALOG_HISTORY["1.0.0"]["screw"]
    for task in ("push", "pull", "pickup"):
        assert catalog_1_1.task_digest(task) != CATALOG_HISTORY["1.0.0"][task]
    for task in SPLITS:
        assert catalog.task_digest(task) != catalog_1_1.task_digest(task)
    path = built_catalog.root / "catalog.json"
    doc = json.loads(path.read_text())
    part = next(p for p in doc["parts"] if p["id"] == "drawer-v00-body")
    part["primitives"][0]["size"][0] += 0.001
    path.write_text(json.dumps(doc))
    changed = Catalog.load(built_catalog.root)
    assert changed.task_digest("push") != catalog.task_digest("push")
    assert changed.task_digest("screw") == catalog.task_digest("screw")


def test_records_of_another_catalog_are_refused(catalog, catalog_1_1):
    from a3d_bench.parts.catalog import CatalogMismatch

    catalog_1_1.check_record("screw", "1.0.0", None, "dataset x")  # same screw content: accepted
    catalog.check_record("push", catalog.catalog_version, catalog.task_digest("push"), "dataset x")
    with pytest.raises(CatalogMismatch, match=r"dataset x was made on catalog 1.0.0 whose push furniture differs "
                                              r"from this catalog 1.1.0"):
        catalog_1_1.check_record("push", "1.0.0", None, "dataset x")
    with pytest.raises(CatalogMismatch, match=r"catalog 1.1.0 .*this catalog 2.0.0"):
        catalog.check_record("screw", "1.1.0", catalog_1_1.task_digest("screw"), "dataset x")
    with pytest.raises(CatalogMismatch, match="records catalog '0.9' and no digest"):
        catalog.check_record("pull", "0.9", None, "run y")


def test_variants_really_differ_in_geometry(catalog):
    """Not just scale: desk tops have different vertex counts, drawers different handle positions."""
    tops = [p for p in catalog.parts.values() if p.furniture_type == "desk" and p.role == "base"]
    assert len({len(p.primitives[0].polygon) for p in tops}) >= 3
    handles = {tuple(np.round(catalog.part(a.operated_part).primitives[-1].pos[1:], 3))
               for a in catalog.assemblies.values() if a.furniture_type == "drawer"}
    assert len(handles) >= 4
    holes = {a.coupling.anchor[:2] for a in catalog.assemblies.values() if a.furniture_type == "desk"}
    assert len(holes) >= 20


def test_committed_catalog_matches_generators(catalog, built_catalog):
    assert catalog.verify() == []
    assert (catalog.root / "catalog.json").read_bytes() == (built_catalog.root / "catalog.json").read_bytes()


def test_build_twice_identical_hashes(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    build_catalog(a)
    build_catalog(b)
    ja, jb = json.loads((a / "catalog.json").read_text()), json.loads((b / "catalog.json").read_text())
    assert ja == jb
    for f in (a / "meshes").iterdir():
        assert sha256_file(f) == sha256_file(b / "meshes" / f.name)


def test_verify_names_changed_file(built_catalog):
    target = built_catalog.root / "meshes" / "desk-v03-top.obj"
    target.write_bytes(target.read_bytes() + b"# tampered\n")
    problems = built_catalog.verify()
    assert len(problems) == 1 and "meshes/desk-v03-top.obj" in problems[0]
    res = CliRunner().invoke(app, ["assets", "verify", "--root", str(built_catalog.root)])
    assert res.exit_code == 1 and "desk-v03-top.obj" in res.output


def test_unknown_part_lists_valid(catalog):
    with pytest.raises(CatalogError, match="unknown part id 'desk-nope'.*desk-v00-top"):
        catalog.part("desk-nope")
    res = CliRunner().invoke(app, ["assets", "show", "desk-nope"])
    assert res.exit_code == 2 and "valid:" in res.output


def test_unknown_furniture_type_lists_valid():
    with pytest.raises(CatalogError, match="unknown furniture type 'sofa'.*desk"):
        get_furniture_type("sofa")
    res = CliRunner().invoke(app, ["assets", "list", "--type", "sofa"])
    assert res.exit_code == 2 and "stool" in res.output


@pytest.mark.parametrize("params, match", [
    ({"width": -1.0}, r"width=-1.0 is outside the accepted range \[0.3, 1.0\]"),
    ({"shape": "circle"}, r"shape='circle' is not one of \['rectangle', 'trapezoid', 'triangle', 'polygon'\]"),
    ({"colour": "red"}, r"unknown parameter\(s\) \['colour'\]; valid: \["),
    ({"depth": "wide"}, r"depth='wide' must be a number"),
])
def test_malformed_parameters(params, match):
    with pytest.raises(CatalogError, match=match):
        get_furniture_type("desk").generate("custom", params)


def test_every_type_generates_with_defaults():
    for name in furniture_types():
        parts, assemblies = get_furniture_type(name).generate("defaults", {})
        assert parts and assemblies


def test_incompatible_catalog_schema(built_catalog):
    path = built_catalog.root / "catalog.json"
    doc = json.loads(path.read_text())
    doc["schema_version"] = "9.0"
    path.write_text(json.dumps(doc))
    with pytest.raises(CatalogError, match="schema '9.0' is incompatible"):
        Catalog.load(built_catalog.root)
