"""Where a trial's time goes, phase by phase (issue 43 item 4): the reset's rebuild and observation
split into their parts, the attempt into physics and the rest.

One trial is what benchmarks/trials.py times: reset(seed) + the heuristic's decision + one support
attempt. Over `--trials` trials per task (after a warm-up reset), each phase's mean wall time per
trial, in ms, from timers wrapped around the library's own methods (nested phases are indented:
their time is part of the line above):

    trial                    the whole trial
      reset                  env.reset (rebuild, episode initialisation, observation)
        clear                ManiSkill's scene clean-up (and our cheap garbage collection)
        load robots          both robots' articulations, controllers (URDF builders reused)
        load scene           the table and the assembly's parts
        sensors              the four cameras of the new scene
        after reconfigure    coupling joint, tool-arm model, decimated visuals
        initialise           pose, settle (physics), tool-arm mount (IK)
        observe              the observation: render (capture + textures) and fuse (cloud + FPS)
      decide                 the heuristic's act()
      attempt                run_attempt (approach, hold, operation, back-off)
    physics                  time inside ManiSkillScene.step (settle + attempt)

`--cprofile N` also prints the N functions with the most own time over all trials (cProfile: its
overhead inflates Python-heavy phases; the phase table above is measured without it).

    .venv/bin/python benchmarks/trial_profile.py [--trials 20] [--tasks screw,push,pull,pickup] [--cprofile 25]
"""
from __future__ import annotations

import argparse
import collections
import time

PHASES = [  # (label, depth, owner, attribute): owner "env" = the task env class
    ("reset", 1, None, None),
    ("clear", 2, "env", "_clear"),
    ("load robots", 2, "env", "_load_agent"),
    ("load scene", 2, "env", "_load_scene"),
    ("sensors", 2, "env", "_setup_sensors"),
    ("after reconfigure", 2, "env", "_after_reconfigure"),
    ("initialise", 2, "env", "_initialize_episode"),
    ("tool-arm mount (IK)", 3, "tool_arm", "mount"),
    ("observe", 2, "env", "observe"),
    ("camera capture", 3, "camera", "capture"),
    ("fuse", 3, "observation", "fuse_camera_points"),
    ("decide", 1, None, None),
    ("attempt", 1, None, None),
]


def profile_task(task: str, trials: int, cprofile: int = 0) -> tuple[dict, str]:
    """({phase: mean seconds per trial}, cProfile text or "")."""
    import cProfile
    import io
    import pstats

    from mani_skill.envs.scene import ManiSkillScene
    from mani_skill.sensors.camera import Camera

    import a3d_bench.tasks.base_env as base_env
    from a3d_bench.eval.runner import make_env
    from a3d_bench.methods import make_method
    from a3d_bench.sim.tool_arm import ToolArm
    from timers import patch, restore

    clock: collections.Counter = collections.Counter()
    env = make_env(task, "train")
    u = env.unwrapped
    cls = type(u)
    owners = {"env": cls, "tool_arm": ToolArm, "camera": Camera, "observation": base_env}
    saved = [patch(owners[owner], attr, clock, label) for label, _, owner, attr in PHASES if owner is not None]
    saved.append(patch(ManiSkillScene, "step", clock, "physics"))
    prof = cProfile.Profile() if cprofile else None
    try:
        method = make_method("heuristic")
        method.bind(task)
        env.reset(seed=0)  # warm-up: the scene build and the first render are per-process costs
        clock.clear()
        for i in range(trials):
            seed = 100 + i
            if prof:
                prof.enable()
            t0 = time.perf_counter()
            obs, _ = env.reset(seed=seed)
            t1 = time.perf_counter()
            method.reset(seed)
            action = method.act(obs, []).action
            t2 = time.perf_counter()
            u.run_attempt(action)
            t3 = time.perf_counter()
            if prof:
                prof.disable()
            clock["reset"] += t1 - t0
            clock["decide"] += t2 - t1
            clock["attempt"] += t3 - t2
            clock["trial"] += t3 - t0
    finally:
        restore(saved)
        env.close()
    text = ""
    if prof:
        buf = io.StringIO()
        pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(cprofile)
        text = buf.getvalue()
    return {k: v / trials for k, v in clock.items()}, text


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--tasks", default="screw,push,pull,pickup")
    ap.add_argument("--cprofile", type=int, default=0, metavar="N", help="also print the top N functions by own time")
    args = ap.parse_args()
    if args.trials < 1:
        ap.error(f"--trials must be >= 1, got {args.trials}")
    tasks = args.tasks.split(",")
    results = {}
    texts = {}
    for task in tasks:
        results[task], texts[task] = profile_task(task, args.trials, args.cprofile)
    print(f"mean ms per trial over {args.trials} trials (after a warm-up reset)")
    print(f"{'phase':28s}" + "".join(f"{t:>9s}" for t in tasks))
    rows = [("trial", 0)] + [(label, depth) for label, depth, _, _ in PHASES] + [("physics", 0)]
    for label, depth in rows:
        name = "  " * depth + label
        print(f"{name:28s}" + "".join(f"{results[t].get(label, 0.0) * 1000:9.1f}" for t in tasks))
    print(f"{'trial / physics':28s}" + "".join(f"{results[t]['trial'] / results[t]['physics']:9.2f}" for t in tasks))
    for task, text in texts.items():
        if text:
            print(f"\n== {task}: cProfile, own time\n{text}")


if __name__ == "__main__":
    main()
