"""provenance.py's rules, one table per record kind: the same record, a moved file, a changed file,
a field added later at its default (and away from it), a changed default; and that the declared
defaults are the code's."""
from __future__ import annotations

import copy

import pytest

from a3d_bench.provenance import (A3D_MODEL, CELL, CELL_SAME_METHOD, CELL_STALE, DATASET, DP3_MODEL,
                                  FIRST_REVISION, SAMPLER_SETTINGS, revision_of)


def _cell(**method_config) -> dict:
    mc = {"checkpoint": "runs/a/model.pt", "checkpoint_sha256": "aa" * 8, "seed": 0, "top_k": 8, "revision": 2,
          "dataset": {"name": "a3d-push-train", "sha256": "dd" * 8, "path": "datasets/a/1.0.0"}, **method_config}
    return {"eval": {"task": "push", "method": "a3d", "split": "train", "episodes": 100, "rounds": 3, "seed": 0,
                     "method_kwargs": {"checkpoint": "runs/a/model.pt"}, "task_overrides": {}},
            "task_config": {"max_attempts": 3}, "method_config": mc, "catalog_version": "2.0.0",
            "catalog_digest": "cc" * 8, "a3d_bench_version": "1.0.0", "benchmark_version": "1.0"}


def _moved(rec: dict) -> dict:
    r = copy.deepcopy(rec)
    r["eval"]["method_kwargs"]["checkpoint"] = r["method_config"]["checkpoint"] = "/elsewhere/model.pt"
    r["method_config"]["dataset"]["path"] = "/elsewhere/data"
    return r


def _changed(rec: dict) -> dict:
    r = _moved(rec)
    r["method_config"]["checkpoint_sha256"] = "bb" * 8
    return r


def _no_digest(rec: dict) -> dict:
    r = copy.deepcopy(rec)
    del r["method_config"]["checkpoint_sha256"]
    return r


def _without_revision(rec: dict) -> dict:
    r = copy.deepcopy(rec)
    del r["method_config"]["revision"]
    return r


CELL_CASES = [
    ("the same record", lambda r: copy.deepcopy(r), []),
    ("moved files, the same digests", _moved, []),
    ("a changed checkpoint", _changed, ["method_config.checkpoint_sha256"]),  # the paths are not compared
    ("a location without its digest is compared", _no_digest,
     ["eval.method_kwargs.checkpoint", "method_config.checkpoint", "method_config.checkpoint_sha256"]),
    ("another setting", lambda r: {**r, "method_config": {**r["method_config"], "top_k": 4}}, ["method_config.top_k"]),
]


@pytest.mark.parametrize("what,change,differs", CELL_CASES, ids=[c[0] for c in CELL_CASES])
def test_cell_records(what, change, differs):
    rec = _cell()
    assert CELL.differences(rec, change(rec)) == differs


def test_a_cell_without_a_revision_reads_at_the_first():
    rec = _cell(revision=FIRST_REVISION)
    assert CELL.differences(_without_revision(rec), rec) == []
    assert revision_of(_without_revision(rec)["method_config"]) == FIRST_REVISION
    assert CELL.differences(_without_revision(rec), _cell(revision=2)) == ["method_config.revision"]
    assert revision_of(None) == FIRST_REVISION


def test_the_purposes_compare_their_part_only():
    rec = _cell()
    other = {**copy.deepcopy(rec), "a3d_bench_version": "1.0.1", "catalog_digest": "ee" * 8}
    assert CELL.differences(rec, other) == ["a3d_bench_version", "catalog_digest"]  # a resume: everything
    assert CELL.differences(rec, other, CELL_STALE) == []
    assert CELL.differences(rec, _moved(rec), CELL_SAME_METHOD) == []
    # a key on one side only is a difference whichever side has it (a setting added without a default)
    grown = _cell(new_setting=1)
    assert CELL.differences(rec, grown, CELL_SAME_METHOD) == CELL.differences(grown, rec, CELL_SAME_METHOD) \
        == ["method_config.new_setting"]


def _dataset(**kw) -> dict:
    return {"task": "push", "split": "train", "samples": 10, "sampler": "hybrid", "random_weight": 0.5, "seed": 0,
            **kw}


DATASET_CASES = [
    ("the same record", _dataset(), _dataset(), []),
    ("added at its default = left out", _dataset(side_weight=0.0, random_max_tilt=30.0), _dataset(), []),
    ("added away from its default", _dataset(face_weight=0.2), _dataset(), ["face_weight"]),
    ("a changed setting", _dataset(seed=1), _dataset(), ["seed"]),
]


@pytest.mark.parametrize("what,a,b,differs", DATASET_CASES, ids=[c[0] for c in DATASET_CASES])
def test_dataset_records(what, a, b, differs):
    assert DATASET.differences(a, b) == differs


def test_a_dataset_is_written_as_the_published_sets_were():
    full = _dataset(side_weight=0.0, random_max_tilt=30.0, face_weight=0.0, face_top_band=0.0)
    assert DATASET.written(full) == _dataset()  # a set made before the four settings: its bytes stay
    assert DATASET.written(_dataset(face_top_band=0.1)) == _dataset(face_top_band=0.1)
    assert DATASET.read(_dataset())["random_max_tilt"] == 30.0


def test_a_changed_default_makes_an_older_record_read_differently():
    from dataclasses import replace

    from a3d_bench.provenance import Added, RecordKind

    kind = RecordKind("x", added=(Added(("tilt",), 30.0, "v2"),), omit_at_default=True)
    moved = RecordKind("x", added=(Added(("tilt",), 45.0, "v2"),), omit_at_default=True)
    old = kind.written({"a": 1, "tilt": 30.0})
    assert old == {"a": 1}
    assert kind.differences(old, {"a": 1, "tilt": 30.0}) == []
    assert moved.differences(old, {"a": 1, "tilt": 30.0}) == ["tilt"]  # read at 45: not the record it was
    assert replace(kind, added=()).differences(old, {"a": 1, "tilt": 30.0}) == ["tilt"]


def test_the_declared_defaults_are_the_codes():
    from a3d_bench.methods import make_method
    from a3d_bench.methods.random import DEFAULT_MAX_TILT
    from a3d_bench.workflows.generate import GenerateConfig

    gen = GenerateConfig("push", "train", samples=10, out="runs/x")
    for a in DATASET.added:
        (name,) = a.path
        assert getattr(gen, name) == a.default, name
    assert DATASET.read({})["random_max_tilt"] == DEFAULT_MAX_TILT
    assert SAMPLER_SETTINGS.added == DATASET.added
    # the sampler writes its settings as the datasets do: none of the four at their defaults
    assert not {"side_weight", "face_weight", "face_top_band", "random_max_tilt"} & set(make_method("hybrid").config())


@pytest.mark.parametrize("kind,stored,expect", [
    (A3D_MODEL, {}, {"displacement": "raw_m", "kl_free_bits": 0.0, "motion_field_dim": 0, "frame": "world",
                     "op_relative": False}),
    # KL free bits came with the displacement: a config that has a displacement keeps its own default
    (A3D_MODEL, {"displacement": "unit"}, {"displacement": "unit", "motion_field_dim": 0, "frame": "world",
                                           "op_relative": False}),
    (A3D_MODEL, {"frame": "operation", "op_relative": True, "motion_field_dim": 8, "displacement": "unit",
                 "kl_free_bits": 0.5}, None),
    (DP3_MODEL, {}, {"frame": "world", "grasp_state": False}),
    (DP3_MODEL, {"frame": "operation", "grasp_state": True}, None),
])
def test_checkpoint_model_configs(kind, stored, expect):
    assert kind.read(stored) == (stored if expect is None else expect)


def test_a_cell_resumed_after_its_checkpoint_moved_still_reads():
    """ResultsStore keeps the first run's eval (the old path) beside the resumed run's identity (the
    new path); the cell reader compares them by the checkpoint's sha256, not path for path."""
    from a3d_bench.results.cell import _evals_differ

    first = _cell()
    resumed = _moved(first)
    assert not _evals_differ(first["eval"], resumed)
    assert _evals_differ({**first["eval"], "seed": 1}, resumed)  # another sample is another cell
    assert _evals_differ(first["eval"], _no_digest(resumed))  # without a digest the path is all there is


def test_a_methods_revision_is_derived_from_its_declared_changes():
    from a3d_bench.methods.registry import resolve
    from a3d_bench.provenance import BehaviourChange, revision_from

    changes = (BehaviourChange("everywhere"), BehaviourChange("a pick-up fix", ("pickup",)))
    assert [revision_from(changes, t) for t in ("screw", "pickup")] == [2, 3]
    assert revision_from((), "screw") == FIRST_REVISION
    # the built-in methods' revisions, as every stored 1.0 cell recorded them
    assert {t: resolve("a3d").revision_on(t) for t in ("screw", "push", "pull", "pickup")} == \
        {"screw": 2, "push": 3, "pull": 3, "pickup": 2}
    assert resolve("oracle").revision_on("pickup") == 3 and resolve("oracle-blind").revision_on("pull") == 2
    assert resolve("heuristic").revision_on("pickup") == 2 and resolve("random").revision_on("pickup") == 1
