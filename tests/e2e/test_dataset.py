"""The HDF5 interaction dataset: real generation (ManiSkill physics), round trip, kill -9 and resume,
corruption and version errors."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from a3d_bench.workflows.generate import GenerateConfig, generate
from a3d_bench.data.schema import FIELDS, STR, DatasetError, sample_shape
from a3d_bench.data.store import read_manifest, validate
from a3d_bench.data.torch_dataset import InteractionDataset

CLI = [sys.executable, "-m", "a3d_bench.cli"]
ARGS = ["generate", "--task", "screw", "--split", "train", "--samples", "6", "--seed", "4", "--quiet"]


@pytest.fixture(scope="module")
def reference_dataset(tmp_path_factory):
    """An uninterrupted run (2 workers): the reference for round trip and resume."""
    root = tmp_path_factory.mktemp("ref")
    return generate(GenerateConfig("screw", "train", samples=6, seed=4, workers=2, out=str(root)), progress=False)


def arrays(d: Path) -> dict:
    with h5py.File(d / "data.h5", "r") as f:
        return {k: f[k][...] for k in f}


def test_round_trip_fields_context_and_rewards(reference_dataset):
    man = read_manifest(reference_dataset)
    assert man["samples"] == 6 and man["schema_version"] == "1.2" and len(man["sha256"]) == 64
    assert man["benchmark_version"] == "1.0" and len(man["catalog_digest"]) == 16
    assert validate(reference_dataset) == []
    with h5py.File(reference_dataset / "data.h5", "r") as f:
        for fld in FIELDS:
            assert f[fld.name].shape == (6,) + sample_shape(fld, man["points_per_part"]), fld.name
            if fld.dtype != STR:
                assert f[fld.name].dtype == np.dtype(fld.dtype), fld.name
        assert f["points"].compression == "gzip"
        # the hidden draw as per-row labels: the episode's draw from its seed, screw's torque_scale
        # raised to its floor (the torque applied; tasks/screw.py)
        from a3d_bench.tasks import ENV_CLASSES
        from a3d_bench.tasks.defaults import UNSUPPORTED_SPIN
        from a3d_bench.tasks.hidden import draw_hidden
        from a3d_bench.tasks.screw import THREAD_OVER_TABLE

        prior = ENV_CLASSES["screw"].hidden_prior
        assert {k for k in f if k.startswith("hidden_")} == {f"hidden_{p.name}" for p in prior}
        for i, seed in enumerate(f["episode_seed"][...]):
            want = draw_hidden(prior, int(seed))
            want["torque_scale"] = max(want["torque_scale"], UNSUPPORTED_SPIN * want["friction_scale"]
                                       * want["mass_scale"] / THREAD_OVER_TABLE)
            assert all(np.isclose(f[f"hidden_{k}"][i], v) for k, v in want.items())
        # op_direction is the label of the true turning sense: -hand x the leg axis (+z for desks)
        assert np.allclose(f["op_direction"][:, 2], -f["hidden_thread_hand"][...], atol=1e-3)
        assert json.loads(f.attrs["config"])["task"] == "screw"
        r = f["reward"][...]
        assert np.all((r >= 0) & (r <= 1))
        assert set(f["sampler"][...].astype(str)) <= {"random", "heuristic"}
    card = (reference_dataset / "README.md").read_text()
    assert card.startswith("# a3d-screw-train 1.0.0")
    assert ("`a3d-bench generate --task screw --split train --samples 6 --sampler hybrid --random-weight 0.5 "
            "--seed 4 --version 1.0.0`") in card
    from importlib.metadata import version

    # the install that made it, to trace a rebuild
    manifest = json.loads((reference_dataset / "manifest.json").read_text())
    assert manifest["environment"]["sapien"] == version("sapien") and manifest["environment"]["numpy"] == version("numpy")
    assert f"sapien {version('sapien')}" in card and "bit for bit" in card
    ds = InteractionDataset(reference_dataset, horizon=3)
    assert len(ds) == 6
    for i in range(len(ds)):
        item = ds[i]
        k = int(item["attempt"])
        assert int(item["context_mask"].sum()) == min(k, 2)
        for j, ci in enumerate(ds.context_indices(i)):  # context = the earlier attempts of the episode
            prev = ds[int(ci)]
            assert int(prev["episode_id"]) == int(item["episode_id"]) and int(prev["attempt"]) == k - len(
                ds.context_indices(i)) + j
            assert np.array_equal(item["context_m"][j].numpy(), prev["m"].numpy())
        assert not item["context_mask"][min(k, 2):].any()
        assert item["points"].shape == (2, 2048, 6)


def test_reproduce_command_carries_every_override():
    from a3d_bench.data.store import reproduce_command

    cfg = {"task": "push", "split": "test", "samples": 10, "sampler": "random", "random_weight": 0.5, "seed": 2,
           "name": "", "task_overrides": {"support_preload": 5.0, "tool_arm_collisions": True}}
    assert reproduce_command(cfg, "2.0.0") == (
        "a3d-bench generate --task push --split test --samples 10 --sampler random --seed 2 "
        "--version 2.0.0 --set support_preload=5.0 --set tool_arm_collisions=true")
    # an explicit --name is recorded in the file, so it is part of the command; the default is not
    assert "--name mine " in reproduce_command({**cfg, "name": "mine"}, "2.0.0")


def test_kill_minus_9_then_resume_equals_uninterrupted(reference_dataset, tmp_path):
    from a3d_bench.faults import KILL_AFTER_ENV

    cmd = CLI + ARGS + ["--out", str(tmp_path), "--workers", "1"]
    chunks = tmp_path / "a3d-screw-train" / "1.0.0" / "chunks"

    def killed_after(n: int) -> None:
        proc = subprocess.run(cmd, start_new_session=True, capture_output=True,
                              env={**os.environ, KILL_AFTER_ENV: str(n)})
        assert proc.returncode == -signal.SIGKILL, proc.stderr[-2000:]
        assert len(list(chunks.glob("ep-*.h5"))) == n and not (chunks.parent / "data.h5").exists()

    killed_after(1)
    first = {p.name: p.stat().st_mtime_ns for p in chunks.glob("ep-*.h5")}
    killed_after(2)  # the resumed run skips the stored episode and writes exactly one more
    assert all(p.stat().st_mtime_ns == first[p.name] for p in chunks.glob("ep-*.h5") if p.name in first)
    assert len(set(p.name for p in chunks.glob("ep-*.h5")) - set(first)) == 1
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    d = chunks.parent
    assert validate(d) == []
    a, b = arrays(reference_dataset), arrays(d)
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(a[k], b[k]), k


def test_corrupt_truncated_wrong_major_missing_manifest(reference_dataset, tmp_path):
    import shutil

    d = tmp_path / "copy"
    shutil.copytree(reference_dataset, d)
    other = tmp_path / "other"
    shutil.copytree(reference_dataset, other)
    # corrupted bytes -> hash mismatch named
    data = bytearray((d / "data.h5").read_bytes())
    data[len(data) // 2] ^= 0xFF
    (d / "data.h5").write_bytes(bytes(data))
    problems = validate(d)
    assert problems and "sha256" in problems[0]
    info = subprocess.run(CLI + ["dataset", "info", str(d)], capture_output=True, text=True)
    assert info.returncode == 1 and "damaged or was changed" in info.stderr, info.stderr[-500:]
    # truncated -> cannot be opened, said clearly (besides the hash)
    (d / "data.h5").write_bytes(bytes(data[: len(data) // 3]))
    problems = validate(d)
    assert any("sha256" in p for p in problems) and any("cannot be opened" in p for p in problems), problems
    # wrong schema major -> refused with the versions named
    man = json.loads((other / "manifest.json").read_text())
    man["schema_version"] = "2.0"
    (other / "manifest.json").write_text(json.dumps(man))
    with pytest.raises(DatasetError, match="schema 2.0 is incompatible with this reader"):
        InteractionDataset(other)
    # missing manifest
    (other / "manifest.json").unlink()
    with pytest.raises(DatasetError, match="no manifest.json"):
        validate(other)
    # a NaN written into a field is named
    nan = tmp_path / "nan"
    shutil.copytree(reference_dataset, nan)
    with h5py.File(nan / "data.h5", "r+") as f:
        f["reward"][0] = np.nan
    assert any("reward: contains NaN" in p for p in validate(nan))
    # nothing else was touched
    assert validate(reference_dataset) == []


def test_validator_names_broken_context_and_a_wrong_success_count(reference_dataset, tmp_path):
    import shutil

    with h5py.File(reference_dataset / "data.h5", "r") as f:
        ep, at = f["episode_id"][...], f["attempt"][...]
    # the hybrid sampler writes multi-attempt episodes: later attempts carry context
    later = np.nonzero(at > 0)[0]
    assert len(later) and all(ep[i] == ep[i - 1] and at[i] == at[i - 1] + 1 for i in later)
    broken = tmp_path / "broken"
    shutil.copytree(reference_dataset, broken)
    i = int(later[-1])
    with h5py.File(broken / "data.h5", "r+") as f:
        f["attempt"][i] = at[i] + 1  # attempt k without its attempt k-1 before it
    problems = validate(broken)
    assert any(f"context references broken at samples [{i}]" in p for p in problems), problems
    count = tmp_path / "count"
    shutil.copytree(reference_dataset, count)
    with h5py.File(count / "data.h5", "r+") as f:
        f["success"][0] = not f["success"][0]
    assert any("success count differs from the manifest" in p for p in validate(count))
    assert validate(reference_dataset) == []


def test_resume_with_another_config_is_refused(reference_dataset):
    with pytest.raises(DatasetError, match="different config.*samples"):
        generate(GenerateConfig("screw", "train", samples=7, seed=4, out=str(reference_dataset.parent.parent)),
                 progress=False)
    # another scene (a task default or override) is another dataset, never a mixed resume
    with pytest.raises(DatasetError, match="different config.*task_config"):
        generate(GenerateConfig("screw", "train", samples=6, seed=4, out=str(reference_dataset.parent.parent),
                                task_overrides={"tool_arm_collisions": True}), progress=False)


@pytest.mark.parametrize("kwargs, match", [
    ({"task": "weld"}, "unknown task 'weld'"), ({"task": "screw", "split": "dev"}, "unknown split 'dev'"),
    ({"task": "screw", "sampler": "clever"}, "unknown sampler 'clever'.*hybrid"),
    ({"task": "screw", "version": "v2"}, "X.Y.Z"),
    ({"task": "screw", "task_overrides": {"tool_arms": "parked"}}, "unknown TaskConfig field.*tool_arm"),
    ({"task": "screw", "task_overrides": {"tool_arm": "floating"}}, "one of posed, got 'floating'"),
])
def test_bad_generate_arguments(kwargs, match):
    with pytest.raises(DatasetError, match=match):
        GenerateConfig(**kwargs)


def test_the_finished_prefix_counts_only_consecutive_episodes_and_only_moves_forward():
    from a3d_bench.data.chunks import FinishedPrefix

    prefix, done = FinishedPrefix(samples=6), {}
    done.update({0: (2, 0, None), 2: (3, 1, None), 3: (3, 0, None)})  # episode 1 still running
    assert not prefix.enough(done) and (prefix.next, prefix.rows) == (1, 2)
    done[1] = (1, 0, None)  # 2 + 1 + 3 = 6 rows in episodes 0..2: enough, episode 3 not needed
    assert prefix.enough(done) and (prefix.next, prefix.rows) == (3, 6)


def test_an_encoded_chunk_reads_back_as_the_rows_written(tmp_path):
    from a3d_bench.data.samples import encode_chunk, read_chunk, write_chunk_bytes

    rows = []
    for i in range(2):
        r = {}
        for fld in FIELDS:
            shape = sample_shape(fld, 8)
            r[fld.name] = (f"s{i}" if fld.dtype == STR else np.full(shape, i + 1, dtype=fld.dtype))
        rows.append(r)
    data = encode_chunk(rows, 8)
    write_chunk_bytes(tmp_path / "ep-0000000-n2-s0.h5", data)
    back = read_chunk(tmp_path / "ep-0000000-n2-s0.h5")
    assert not list(tmp_path.glob("*.tmp"))
    for fld in FIELDS:
        want = np.stack([np.asarray(r[fld.name]) for r in rows]) if fld.dtype != STR else np.array(["s0", "s1"])
        np.testing.assert_array_equal(back[fld.name], want.astype(back[fld.name].dtype))


def test_a_rebuild_of_the_first_episodes_is_checked_against_the_manifest(reference_dataset, tmp_path):
    """The manifest lists each episode's rows and digest; rebuilding the first episodes from the
    manifest's own config (one worker here, two made the reference) gives the same digests, and a
    card whose digest was changed, or that lists none, is named."""
    import shutil

    from a3d_bench.workflows.rebuild_check import check_rebuild

    man = json.loads((reference_dataset / "manifest.json").read_text())
    assert len(man["episode_digests"]) == man["episodes"]
    assert sum(int(e.split(":")[0]) for e in man["episode_digests"]) == man["samples"]
    card = tmp_path / "card"  # what is committed of a published set: its manifest and card, no data.h5
    card.mkdir()
    for name in ("manifest.json", "README.md"):
        shutil.copy(reference_dataset / name, card / name)
    result = check_rebuild(card, episodes=2)
    assert result["matches"] and result["problems"] == [] and result["episodes"] == 2, result
    changed = dict(man, episode_digests=[man["episode_digests"][0], "1:" + "0" * 16, *man["episode_digests"][2:]])
    (card / "manifest.json").write_text(json.dumps(changed))
    result = check_rebuild(card, episodes=2)
    assert not result["matches"] and len(result["problems"]) == 1 and result["problems"][0].startswith("episode 1:")
    (card / "manifest.json").write_text(json.dumps({k: v for k, v in man.items() if k != "episode_digests"}))
    with pytest.raises(DatasetError, match="no episode digests"):
        check_rebuild(card, episodes=1)
    (card / "manifest.json").write_text(json.dumps(dict(man, catalog_digest="0" * 16)))
    with pytest.raises(DatasetError, match="catalog digest 0000000000000000, this install's is"):
        check_rebuild(card, episodes=1)  # refused before any rebuild: other furniture, other data
