"""What the simulation's rate decides: the verdict (success of an attempt for a given support) at
candidate physics settings against a reference setting, on the same seeded scenes and the same
supports. A setting is a physics rate (`400`) or a rate with PhysX's solver position iterations
(`200x30`: 200 Hz with 30 iterations; ManiSkill's default, and every plain rate's, is 15).

Per task and episode seed, one support is chosen on the scene at today's rate (200 Hz) by each of
random, heuristic and oracle (their first attempt), and that same action is then executed on the
same seed's scene at every rate of `--rates`; the reference is `--reference` (2x today's). An
attempt agrees when its verdict equals the reference's. Every attempt is one JSON line in
OUT/TASK.jsonl (resumable: a finished (method, seed, rate) is not run again); `--summary` prints
the agreement table (rate x task), the seconds of simulated attempt per rate, and the cheapest rate
whose verdicts agree with the reference on >= 97 % of all attempts.

    .venv/bin/python benchmarks/verdicts.py --out runs/verdicts --tasks screw,push [--seeds 0:50]
    .venv/bin/python benchmarks/verdicts.py --out runs/verdicts --summary
    .venv/bin/python benchmarks/verdicts.py --out runs/verdicts --rates 200x30 --reference 200x30
    .venv/bin/python benchmarks/verdicts.py --out runs/verdicts --summary --reference 200x30
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

TODAY = 200
RATES = ("100", "120", "160", "200", "400")
DEFAULT_ITERATIONS = 15  # ManiSkill's SceneConfig.solver_position_iterations
METHODS = {"random": 50, "heuristic": 50, "oracle": 25}  # attempts per task (episode seeds) and method
AGREEMENT = 0.97


def parse_setting(text: str) -> tuple[int, int | None]:
    """'400' -> (400, None); '200x30' -> (200, 30): a rate and, if given, the solver position iterations."""
    rate, _, iters = str(text).partition("x")
    return int(rate), (int(iters) if iters else None)


def label(rate: int, iterations) -> str:
    return f"{rate}" if iterations in (None, DEFAULT_ITERATIONS) or iterations != iterations else f"{rate}x{int(iterations)}"


def _done(path: Path) -> set[tuple]:
    if not path.exists():
        return set()
    return {(r["method"], r["seed"], label(r["rate"], r.get("iterations")))
            for r in map(json.loads, path.read_text().splitlines()) if r}


def _env(task: str, setting: str):
    from a3d_bench.tasks.make import make_env

    rate, iters = parse_setting(setting)
    extra = {} if iters is None else {"sim_config": {"scene_config": {"solver_position_iterations": iters}}}
    return make_env(task, "train", {"sim_freq": rate}, **extra)


def run_task(task: str, out: Path, rates: tuple[str, ...], seeds_per_method: dict[str, int], seed0: int) -> None:
    import numpy as np

    from a3d_bench.methods import make_method
    from a3d_bench.methods.env_access import env_for

    path = out / f"{task}.jsonl"
    done = _done(path)
    today = str(TODAY)
    envs = {r: _env(task, r) for r in sorted(set(rates) | {today})}
    with open(path, "a") as f:
        for name, n in seeds_per_method.items():
            method = make_method(name, seed=seed0)
            method.bind(task)
            for seed in range(seed0, seed0 + n):
                if all((name, seed, r) in done for r in rates):
                    continue
                env = envs[today]
                obs, _ = env.reset(seed=seed)
                method.reset(seed)
                decision = method.act(obs, [], env=env_for(method, env.unwrapped))
                action = decision.action
                for r in rates:
                    if (name, seed, r) in done:
                        continue
                    e = envs[r]
                    e.reset(seed=seed)
                    t0 = time.perf_counter()
                    _, _, _, _, info = e.step(action)
                    res = info["result"]
                    rate, iters = parse_setting(r)
                    f.write(json.dumps({"task": task, "method": name, "seed": seed, "rate": rate,
                                        **({} if iters is None else {"iterations": iters}),
                                        "success": bool(res.success), "reason": res.reason,
                                        "max_translation": float(res.max_translation),
                                        "max_rotation": float(res.max_rotation),
                                        "sim_time": float(res.sim_time),
                                        "wall_s": time.perf_counter() - t0,
                                        "action": None if action is None else
                                        np.round(np.r_[action.point, action.direction], 6).tolist()}) + "\n")
                    f.flush()
    for e in envs.values():
        e.close()


def summary(out: Path, reference: str) -> str:
    import pandas as pd

    rows = [json.loads(line) for p in sorted(out.glob("*.jsonl")) for line in p.read_text().splitlines() if line]
    df = pd.DataFrame(rows)
    df["rate"] = [label(r, i) for r, i in zip(df["rate"], df.get("iterations", [None] * len(df)))]
    reference = label(*parse_setting(reference))
    ref = df[df["rate"] == reference].set_index(["task", "method", "seed"])["success"]
    df = df.join(ref.rename("reference"), on=["task", "method", "seed"])
    df = df[df["reference"].notna()]
    df["agrees"] = df["success"] == df["reference"].astype(bool)
    table = df.pivot_table(index="rate", columns="task", values="agrees", aggfunc="mean") * 100
    table["all"] = df.groupby("rate")["agrees"].mean() * 100
    n = df.groupby("rate").size()
    cost = df.groupby("rate")["wall_s"].mean()
    lines = [f"Verdict agreement with {reference} (Hz[xiterations]; % of attempts; {int(n.max())} attempts per setting over "
             f"{df['task'].nunique()} tasks, supports of {', '.join(sorted(df['method'].unique()))}):", "",
             "| setting | " + " | ".join(table.columns) + " | attempts | wall s per attempt |",
             "|---:|" + "---:|" * (len(table.columns) + 2)]
    for rate, row in table.iterrows():
        lines.append(f"| {rate} | " + " | ".join(f"{v:.1f}" for v in row.values) + f" | {n[rate]} | {cost[rate]:.2f} |")
    today = str(TODAY)
    by_method = df[df["rate"] == today].groupby("method")["agrees"].mean() * 100
    lines += ["", f"{today} against {reference} by method: "
              + ", ".join(f"{m} {v:.1f} %" for m, v in by_method.items())]
    ok = [r for r in table.index if r != reference and table.loc[r, "all"] >= 100 * AGREEMENT]
    cheapest = min(ok, key=lambda s: parse_setting(s)[0] * (parse_setting(s)[1] or DEFAULT_ITERATIONS)) if ok else "none"
    lines.append(f"Cheapest setting agreeing on >= {100 * AGREEMENT:g} % of attempts: "
                 f"{cheapest} (today {today}: {table.loc[today, 'all']:.1f} %)")
    success = df.pivot_table(index="rate", columns="task", values="success", aggfunc="mean") * 100
    lines += ["", "Success % of the same supports per setting:", "", "| setting | " + " | ".join(success.columns) + " |",
              "|---:|" + "---:|" * len(success.columns)]
    for rate, row in success.iterrows():
        lines.append(f"| {rate} | " + " | ".join(f"{v:.1f}" for v in row.values) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=Path("runs/verdicts"))
    ap.add_argument("--tasks", default="screw,push,pull,pickup")
    ap.add_argument("--rates", default=",".join(RATES), help="settings: RATE or RATExITERATIONS, comma-separated")
    ap.add_argument("--reference", default=str(2 * TODAY), help="the reference setting (RATE or RATExITERATIONS)")
    ap.add_argument("--seed0", type=int, default=3000, help="first episode seed (train tier)")
    ap.add_argument("--scale", type=float, default=1.0, help="multiply the attempts per method")
    ap.add_argument("--summary", action="store_true")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    if a.summary:
        print(summary(a.out, a.reference))
        return
    rates = tuple(label(*parse_setting(r)) for r in a.rates.split(","))
    reference = label(*parse_setting(a.reference))
    if reference not in rates:
        rates += (reference,)
    per = {m: max(1, round(n * a.scale)) for m, n in METHODS.items()}
    for task in a.tasks.split(","):
        run_task(task, a.out, rates, per, a.seed0)
        print(f"{task}: done", flush=True)


if __name__ == "__main__":
    main()
