"""The A3D envs with ManiSkill's own tools (issue 59): RecordEpisode writes a video and a
trajectory of an episode and ManiSkill's trajectory replay replays it, ManiSkillVectorEnv steps
and auto-resets, demo_random_action runs, and `evaluate --video` films the protocol's episodes
without changing them. One episode per tool and env."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import h5py
import numpy as np
import pytest
import torch

import a3d_bench.envs  # noqa: F401
from a3d_bench.methods import make_method
from a3d_bench.tasks import TASKS

ROOT = Path(__file__).resolve().parents[2]


def _record(task: str, out: Path, save_video: bool = True) -> dict:
    from mani_skill.utils.wrappers import RecordEpisode

    env = RecordEpisode(gym.make(TASKS[task], render_mode="rgb_array", render_backend="cpu"), str(out),
                        save_video=save_video, save_trajectory=True, render_substeps=save_video, video_fps=20,
                        info_on_video=False)
    method = make_method("heuristic")
    method.bind(task)
    obs, info = env.reset(seed=3)
    assert "reconfigure" in info
    results, done = [], False
    while not done:
        obs, reward, terminated, truncated, info = env.step(method.act(obs, []).action.to_vector())
        assert reward.shape == terminated.shape == truncated.shape == (1,)
        results.append(info["result"])
        done = bool(terminated | truncated)
    env.close()
    return {"results": results}


@pytest.mark.parametrize("task", sorted(TASKS))
def test_record_episode_writes_a_video_of_the_attempts_and_a_trajectory(task, tmp_path):
    import imageio.v3 as iio

    rec = _record(task, tmp_path)
    (video,) = tmp_path.glob("*.mp4")
    frames = iio.imread(video)
    assert frames.shape[1:] == (512, 512, 3) and len(frames) > 5 * len(rec["results"]), len(frames)
    (traj,) = tmp_path.glob("*.h5")
    meta = json.loads(traj.with_suffix(".json").read_text())
    (episode,) = meta["episodes"]
    assert meta["env_info"]["env_id"] == TASKS[task] and episode["episode_seed"] == 3
    assert episode["elapsed_steps"] == len(rec["results"])
    with h5py.File(traj) as f:
        assert f["traj_0/actions"].shape == (len(rec["results"]), 12)
        assert list(f["traj_0/success"][:]) == [r.success for r in rec["results"]]


@pytest.mark.parametrize("task", sorted(TASKS))
def test_the_trajectory_replays_with_maniskills_replay(task, tmp_path):
    rec = _record(task, tmp_path, save_video=False)
    (traj,) = tmp_path.glob("*.h5")
    r = subprocess.run([sys.executable, "-m", "a3d_bench.cli", "replay", str(traj), "--allow-failure"],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    (replayed,) = [p for p in tmp_path.glob("*.h5") if p != traj]
    with h5py.File(traj) as a, h5py.File(replayed) as b:
        assert np.array_equal(a["traj_0/actions"][:], b["traj_0/actions"][:])
        # every attempt replays to the recorded outcome, from the episode's seed and the actions alone
        assert list(b["traj_0/success"][:]) == list(a["traj_0/success"][:]) == [x.success for x in rec["results"]]


@pytest.mark.parametrize("task", sorted(TASKS))
def test_maniskill_vector_env_steps_and_auto_resets(task):
    from mani_skill.vector.wrappers.gymnasium import ManiSkillVectorEnv

    env = ManiSkillVectorEnv(gym.make(TASKS[task], render_backend="cpu"), auto_reset=True, record_metrics=True)
    env.reset(seed=1)
    env.action_space.seed(1)
    reset_seen = False
    for _ in range(4):  # at most 3 attempts an episode: one auto reset at least
        _, reward, terminated, truncated, info = env.step(torch.as_tensor(env.action_space.sample()))
        assert reward.shape == terminated.shape == (1,) and terminated.dtype == torch.bool
        reset_seen |= "final_info" in info
    assert reset_seen and "episode" in info
    env.close()


@pytest.mark.parametrize("task", sorted(TASKS))
def test_demo_random_action_runs(task, tmp_path):
    r = subprocess.run([sys.executable, "-m", "mani_skill.examples.demo_random_action", "-e",
                        f"a3d_bench.envs:{TASKS[task]}", "--render-mode", "rgb_array", "-rb", "cpu", "--quiet",
                        "--record-dir", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    assert list(tmp_path.glob("*.mp4"))


def test_evaluate_video_films_the_protocols_episodes_unchanged(tmp_path):
    """Filming leaves every support and verdict as it is; the base's motion agrees to 0.5 mm, not bit
    for bit: on catalog 2.0 one attempt of four (episode 1's third, after two resets to the start)
    moves 0.08 mm more when filmed (measured; the same support; benchmark 0.3's cells matched to
    1e-9). The render poses the tool arm at every substep, and its pose reaches the physics there."""
    from a3d_bench.eval.runner import EvalConfig, evaluate

    res = evaluate(EvalConfig("push", "heuristic", "train", episodes=2, rounds=1, seed=0), progress=False,
                   video=tmp_path / "video")
    assert sorted(p.name for p in (tmp_path / "video").glob("*.mp4")) == ["0.mp4", "1.mp4"]
    first = evaluate(EvalConfig("push", "heuristic", "train", episodes=2, rounds=1, seed=0), progress=False)["attempts"]
    assert list(res["attempts"]["success"]) == list(first["success"])
    assert all(np.array_equal(np.asarray(u), np.asarray(v)) for u, v in zip(res["attempts"]["p_sp"], first["p_sp"]))
    assert np.allclose(res["attempts"]["max_translation"], first["max_translation"], rtol=0, atol=5e-4)
