"""A dataset episode whose start scene hides a part from every camera has no observation: generation
gives it no rows and goes on, the finished dataset names it (`skipped_episodes`, manifest and card),
and a dataset without such an episode keeps the attributes (and sha256) it always had.

Episode 547 of a pull train generation at seed 0 (the published a3d-pull-train 5.0.0's) is one:
on drawer-v17 the posed tool arm covers the closed drawer's box in all four cameras."""
from __future__ import annotations

import json
import shutil

import h5py
import pytest

from a3d_bench.data.chunks import chunk_name, finished_chunks
from a3d_bench.data.samples import write_chunk
from a3d_bench.data.store import finalize
from a3d_bench.methods import make_method
from a3d_bench.tasks.make import make_env
from a3d_bench.tasks.observation import PartNotVisible
from a3d_bench.workflows.generate import GenerateConfig, episode_rows

HIDDEN_EPISODE = 547  # pull, train tier, dataset seed 0


@pytest.fixture(scope="module")
def pull_env():
    env = make_env("pull", "train", {})
    yield env
    env.close()


def test_the_hidden_start_scene_is_real_and_gives_no_rows(pull_env):
    cfg = GenerateConfig("pull", "train", samples=10, seed=0)
    with pytest.raises(PartNotVisible):  # the env itself: no pixel of the drawer's box
        pull_env.reset(seed=cfg.episode_seed(HIDDEN_EPISODE))
    method = make_method(cfg.method_name, **cfg.sampler_kwargs)
    method.bind("pull")
    assert episode_rows(pull_env, method, cfg, HIDDEN_EPISODE) == ([], False)
    rows, _ = episode_rows(pull_env, method, cfg, HIDDEN_EPISODE + 2)  # the env goes on after it
    assert len(rows) >= 1


def test_finalize_skips_an_empty_episode_and_names_it(tmp_path):
    cfg = GenerateConfig("screw", "train", samples=4, seed=0, sampler="random", out=str(tmp_path / "out"))
    env = make_env("screw", "train", {})
    method = make_method(cfg.method_name, **cfg.sampler_kwargs)
    method.bind("screw")
    try:
        rows, success = episode_rows(env, method, cfg, 0)
    finally:
        env.close()
    n = env.unwrapped.cfg.points_per_part
    chunks = tmp_path / "chunks"
    chunks.mkdir()
    write_chunk(chunks / chunk_name(0, len(rows), success), rows, n)
    write_chunk(chunks / chunk_name(1, 0, False), [], n)  # an episode without an observation
    shutil.copy(chunks / chunk_name(0, len(rows), success), chunks / chunk_name(2, len(rows), success))
    cfg = GenerateConfig("screw", "train", samples=2 * len(rows), seed=0, sampler="random", out=str(tmp_path / "out"))
    assert finished_chunks(chunks)[1][0] == 0
    path = finalize(cfg, chunks)
    with h5py.File(path, "r") as f:
        assert len(f["success"]) == 2 * len(rows)
        assert json.loads(f.attrs["skipped_episodes"]) == [1]
    man = json.loads((path.parent / "manifest.json").read_text())
    assert man["skipped_episodes"] == [1] and len(man["episode_digests"]) == 1  # episodes 0 and 2 share an id
    assert "episodes skipped" in (path.parent / "README.md").read_text()

    # without an empty chunk: no attribute, no manifest key (published sets keep their bytes)
    (chunks / chunk_name(1, 0, False)).unlink()
    shutil.copy(chunks / chunk_name(0, len(rows), success), chunks / chunk_name(1, len(rows), success))
    path = finalize(cfg, chunks)
    with h5py.File(path, "r") as f:
        assert "skipped_episodes" not in f.attrs
    assert "skipped_episodes" not in json.loads((path.parent / "manifest.json").read_text())
