"""Fast unit tests of the results store's bookkeeping (a3d_bench/eval/results_store.py) for
`make mutation`: what a results folder records about the runs that filled it, which episodes count
as stored, and what --overwrite may remove. No simulator; each test pins one rule that feeds a
reported number or its provenance (which episodes enter the table, which software made them)."""
from __future__ import annotations

import json
import os

import numpy as np
import pytest

from a3d_bench.eval.results_store import RESULT_ENTRIES, ResultsError, ResultsStore, to_plain

IDENT = {"eval": {"method": "heuristic", "task": "push", "split": "train", "seed": 0},
         "task_config": {"max_rotation": 5.0}}


def _config(**extra):
    return {"eval": IDENT["eval"], "environment": {"a3d_bench": "0.3.0"}, **extra}


def _stored(out):
    return json.loads((out / "config.json").read_text())


def test_a_fresh_folder_gets_the_config_with_its_identity(tmp_path):
    """config.json is written before any episode: the run's config plus its identity, nothing else."""
    out = tmp_path / "run"
    store = ResultsStore(out, _config(), IDENT)
    assert _stored(out) == {**_config(), "identity": IDENT}
    assert store.episodes_dir == out / "episodes" and store.episodes_dir.is_dir()
    assert store.done() == {}
    # an empty existing folder is fine, and needs neither --resume nor --overwrite
    empty = tmp_path / "empty"
    empty.mkdir()
    ResultsStore(empty, _config(), IDENT)
    assert _stored(empty)["identity"] == IDENT


def test_a_resumed_run_keeps_the_first_config_and_records_what_changed(tmp_path):
    """Rule: a resumed run never rewrites the first run's config; where its non-identity fields
    differ (another install) it appends them under `resumed`, with how many episodes were stored
    before it; an unchanged resume appends nothing; chained resumes compare with the latest entry."""
    out = tmp_path / "run"
    first = ResultsStore(out, _config(), IDENT)
    first.write_episode(0, 0, {"success": True}, [])
    first.write_episode(0, 1, {"success": False}, [])

    ResultsStore(out, _config(), IDENT, resume=True)  # same software: nothing to record
    assert _stored(out) == {**_config(), "identity": IDENT}

    second = ResultsStore(out, _config(environment={"a3d_bench": "0.3.1"}), IDENT, resume=True)
    cfg = _stored(out)
    assert cfg["environment"] == {"a3d_bench": "0.3.0"}  # the first run's, kept
    assert cfg["resumed"] == [{"episodes_stored": 2, "environment": {"a3d_bench": "0.3.1"}}]
    assert cfg["identity"] == IDENT
    second.write_episode(0, 2, {"success": True}, [])

    # resumed again by the same (new) software: nothing new, the entry stays as it was
    ResultsStore(out, _config(environment={"a3d_bench": "0.3.1"}), IDENT, resume=True)
    assert _stored(out)["resumed"] == [{"episodes_stored": 2, "environment": {"a3d_bench": "0.3.1"}}]

    # a third install: a second entry, counted at three stored episodes; a new field is recorded too
    ResultsStore(out, _config(environment={"a3d_bench": "0.4.0"}, host="b"), IDENT, resume=True)
    assert _stored(out)["resumed"] == [
        {"episodes_stored": 2, "environment": {"a3d_bench": "0.3.1"}},
        {"episodes_stored": 3, "environment": {"a3d_bench": "0.4.0"}, "host": "b"}]
    assert _stored(out)["environment"] == {"a3d_bench": "0.3.0"}


def test_resuming_with_the_stored_config_records_nothing(tmp_path):
    """A run resumed with the config.json it stored (its identity and `resumed` entries inside) is
    the same run: nothing is appended, nothing of the first run's record is lost."""
    out = tmp_path / "run"
    ResultsStore(out, _config(), IDENT).write_episode(0, 0, {"success": True}, [])
    ResultsStore(out, _config(environment={"a3d_bench": "0.3.1"}), IDENT, resume=True)
    stored = _stored(out)
    ResultsStore(out, {**stored, "environment": {"a3d_bench": "0.3.1"}}, IDENT, resume=True)
    assert _stored(out) == stored


def test_a_configs_own_identity_and_resumed_keys_are_never_recorded(tmp_path):
    """A config that carries `identity` or `resumed` keys of its own (another run's config.json
    passed as the config) records neither as a change: the folder's identity is the argument's, its
    resume history its own."""
    out = tmp_path / "run"
    ResultsStore(out, _config(), IDENT).write_episode(0, 0, {"success": True}, [])
    ResultsStore(out, {**_config(), "identity": {"other": 1}, "resumed": [{"episodes_stored": 9}]}, IDENT,
                 resume=True)
    assert _stored(out) == {**_config(), "identity": IDENT}


def test_a_resumed_config_compares_values_as_they_read_back(tmp_path):
    """Values that JSON turns into other types (tuples, paths) are not reported as changes."""
    from pathlib import Path

    out = tmp_path / "run"
    ResultsStore(out, _config(tasks=("push", "pull"), path=Path("a/b")), IDENT)
    ResultsStore(out, _config(tasks=("push", "pull"), path=Path("a/b")), IDENT, resume=True)
    assert "resumed" not in _stored(out)


def test_an_existing_run_is_refused_with_what_it_holds(tmp_path):
    out = tmp_path / "run"
    ResultsStore(out, _config(), IDENT).write_episode(0, 0, {"success": True}, [])
    with pytest.raises(ResultsError) as e:
        ResultsStore(out, _config(), IDENT)
    msg = str(e.value)
    assert f"{out} already holds results (heuristic on push/train): pass --resume" in msg
    assert "--overwrite to replace it" in msg
    # a config.json without an `eval` part still refuses, without a description
    (out / "config.json").write_text(json.dumps({"identity": IDENT}))
    with pytest.raises(ResultsError) as e:
        ResultsStore(out, _config(), IDENT)
    assert f"{out} already holds results: pass --resume" in str(e.value)
    assert len(ResultsStore(out, _config(), IDENT, resume=True).done()) == 1  # nothing was lost


def test_resume_names_every_differing_identity_key_and_keeps_the_folder(tmp_path):
    out = tmp_path / "run"
    ResultsStore(out, _config(), IDENT).write_episode(0, 0, {"success": True}, [])
    before = (out / "config.json").read_text()
    other = {"eval": {**IDENT["eval"], "seed": 1}, "task_config": {"max_rotation": 6.0}, "extra": 1}
    with pytest.raises(ResultsError) as e:
        ResultsStore(out, _config(), other, resume=True)
    assert "differs in eval.seed, extra, task_config.max_rotation)" in str(e.value)
    with pytest.raises(ResultsError) as e:  # only the key that differs is named
        ResultsStore(out, _config(), {**IDENT, "task_config": {"max_rotation": 6.0}}, resume=True)
    assert str(e.value) == (f"cannot resume {out}: it holds a run with another config (differs in task_config.max_rotation); "
                            f"use --overwrite to replace it or another --out")
    assert (out / "config.json").read_text() == before and len(list((out / "episodes").iterdir())) == 1


def _learned(checkpoint, sha="a" * 64, dataset="/old/clone/runs/regen/d"):
    return {**IDENT, "eval": {**IDENT["eval"], "method_kwargs": {"checkpoint": checkpoint}},
            "method_config": {"checkpoint": checkpoint, "checkpoint_sha256": sha, "seed": 0,
                              "dataset": {"path": dataset, "sha256": "d" * 64}}}


def test_a_run_resumes_where_its_checkpoint_moved_but_not_where_it_changed(tmp_path):
    """Rule: where a checkpoint or its dataset lies is not the experiment where their sha256 is
    recorded beside it (a clone elsewhere, a moved file); another sha256 is another experiment."""
    out = tmp_path / "run"
    ResultsStore(out, _config(), _learned("/old/clone/a3d-push.pt")).write_episode(0, 0, {"success": True}, [])
    moved = _learned("/new/clone/a3d-push.pt", dataset="/new/clone/runs/regen/d")
    store = ResultsStore(out, _config(), moved, resume=True)
    assert list(store.done()) == [(0, 0)] and _stored(out)["identity"] == moved  # the new place is recorded
    before = (out / "config.json").read_text()
    with pytest.raises(ResultsError, match=r"differs in method_config.checkpoint_sha256\)"):
        ResultsStore(out, _config(), _learned("/new/clone/a3d-push.pt", sha="b" * 64), resume=True)
    assert (out / "config.json").read_text() == before
    # a location with no digest beside it is all that names the file: it stays part of the identity
    bare = tmp_path / "bare"
    ident = {**IDENT, "method_config": {"checkpoint": "/old/x.pt"}}
    ResultsStore(bare, _config(), ident).write_episode(0, 0, {"success": True}, [])
    with pytest.raises(ResultsError, match="differs in method_config"):
        ResultsStore(bare, _config(), {**IDENT, "method_config": {"checkpoint": "/new/x.pt"}}, resume=True)


@pytest.mark.parametrize("damage", ["not json", json.dumps({"eval": {}}), json.dumps(["identity"])])
def test_a_damaged_config_is_not_resumed(tmp_path, damage):
    out = tmp_path / "run"
    ResultsStore(out, _config(), IDENT).write_episode(0, 0, {"success": True}, [])
    (out / "config.json").write_text(damage)
    with pytest.raises(ResultsError, match="is not a resumable a3d-bench results config"):
        ResultsStore(out, _config(), IDENT, resume=True)
    assert (out / "episodes" / "000-000000.json").exists()


def test_a_file_as_out_is_refused(tmp_path):
    f = tmp_path / "results"
    f.write_text("x")
    for kw in ({}, {"resume": True}, {"overwrite": True}):
        with pytest.raises(ResultsError, match=f"--out {f} is a file, not a folder"):
            ResultsStore(f, _config(), IDENT, **kw)
    assert f.read_text() == "x"


def test_overwrite_removes_exactly_the_result_entries(tmp_path):
    """Rule: --overwrite removes what a run writes (RESULT_ENTRIES, files or folders, links not
    followed) and nothing else in the folder."""
    assert set(RESULT_ENTRIES) == {"config.json", "episodes", "episodes.csv", "attempts.csv", "episodes.parquet",
                                   "attempts.parquet", "summary.json", "recording.json", "not_run.json",
                                   "cell-manifest.json"}
    out = tmp_path / "run"
    ResultsStore(out, _config(), IDENT).write_episode(0, 0, {"success": True}, [])
    for name in RESULT_ENTRIES:
        if name not in ("config.json", "episodes"):
            (out / name).write_text("old")
    keep = tmp_path / "keep"
    keep.mkdir()
    (keep / "precious.txt").write_text("mine")
    os.symlink(keep, out / "link-to-mine")
    (out / "notes.txt").write_text("mine")
    ResultsStore(out, _config(), IDENT, overwrite=True)
    assert sorted(p.name for p in out.iterdir()) == ["config.json", "episodes", "link-to-mine", "notes.txt"]
    assert list((out / "episodes").iterdir()) == [] and (keep / "precious.txt").read_text() == "mine"


def test_overwrite_unlinks_a_linked_result_entry_without_following_it(tmp_path):
    out = tmp_path / "run"
    ResultsStore(out, _config(), IDENT)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "000-000000.json").write_text("{}")
    import shutil

    shutil.rmtree(out / "episodes")
    os.symlink(elsewhere, out / "episodes")
    ResultsStore(out, _config(), IDENT, overwrite=True)
    assert (elsewhere / "000-000000.json").exists() and not (out / "episodes").is_symlink()


def test_stored_episodes_round_trip_with_their_keys(tmp_path):
    """Rule: the episode file is named RRR-EEEEEE.json and done() keys it (round, episode); numpy
    values are stored as plain numbers; a stray or half-named file is not an episode."""
    store = ResultsStore(tmp_path / "run", _config(), IDENT)
    row = {"success": np.bool_(True), "reward": np.float32(0.5), "motion": np.arange(3, dtype=np.int64)}
    store.write_episode(2, 17, row, [{"reward": np.float64(0.25)}])
    store.write_episode(0, 3, {"success": False}, [])
    assert sorted(p.name for p in store.episodes_dir.iterdir()) == ["000-000003.json", "002-000017.json"]
    done = store.done()
    assert list(done) == [(0, 3), (2, 17)]
    assert done[(2, 17)] == {"episode": {"success": True, "reward": 0.5, "motion": [0, 1, 2]},
                             "attempts": [{"reward": 0.25}]}
    for stray in ("notes.json", "1-2-3.json", "a-b.json"):
        (store.episodes_dir / stray).write_text("{}")
    (store.episodes_dir / "001-000001.json").write_text("{half written")
    (store.episodes_dir / "001-000002.txt").write_text("{}")
    assert list(store.done()) == [(0, 3), (2, 17)]


def test_discard_removes_the_episodes_only(tmp_path):
    out = tmp_path / "run"
    store = ResultsStore(out, _config(), IDENT)
    store.write_episode(0, 0, {"success": True}, [])
    store.write_episode(0, 1, {"success": True}, [])
    (store.episodes_dir / "readme.txt").write_text("x")
    store.discard_episodes()
    assert store.done() == {} and (store.episodes_dir / "readme.txt").exists()
    assert _stored(out)["identity"] == IDENT


def test_to_plain_refuses_what_json_cannot_hold():
    assert to_plain(np.int16(3)) == 3 and type(to_plain(np.int16(3))) is int
    assert to_plain(np.zeros((2, 1))) == [[0.0], [0.0]]
    with pytest.raises(TypeError, match="cannot store set in a results file"):
        to_plain({1})


def test_an_unwritable_folder_fails_before_any_episode(tmp_path):
    if os.geteuid() == 0:  # root writes anywhere: make the target's parent a file instead
        parent = tmp_path / "file"
        parent.write_text("x")
        with pytest.raises(ResultsError, match=f"^cannot write results to {parent / 'run'}: Not a directory$"):
            ResultsStore(parent / "run", _config(), IDENT)
    else:
        ro = tmp_path / "ro"
        ro.mkdir(mode=0o500)
        with pytest.raises(ResultsError, match="cannot write results to"):
            ResultsStore(ro / "run", _config(), IDENT)
