"""Write the card (JSON beside it) of a shipped checkpoint: what it is, what it was trained on,
with which command, and what training cost. Usage:

    .venv/bin/python scripts/checkpoint_card.py assets/checkpoints/{a3d,dp3}-TASK.pt RUN_DIR

RUN_DIR is the training run (its last.pt holds the history), or the `a3d-bench adapt` run of an
adapted checkpoint: its card then keeps the training record of the card beside the checkpoint it
adapted (read before this one is written, so the two may be the same file; re-run on a card it
wrote, it keeps that card's record of where the model came from) and adds
`online_adaptation` (config, episodes, fresh rows, measured seconds and core-hours, the command);
an adapted checkpoint adapted again also keeps its card's online phases as `earlier_online_adaptations`.
The training cost is the sum of the steps' measured seconds (A3D records them per step since a3d-bench 0.3.0.dev0, DP3 since 0.3.0;
for steps without a record the card says how many are missing) and, in core-hours, each step's
seconds times the torch threads it ran with (recorded per step, so a run resumed with another
--threads counts right; older records fall back to the run's --threads).
"""
from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import torch

pt, run = Path(sys.argv[1]), Path(sys.argv[2])
ck = torch.load(pt, weights_only=True)
adapted = "adapt_config" in ck
if adapted:  # RUN_DIR is the `a3d-bench adapt` run; the training run's record is the card of the model it adapted
    base_card = json.loads(Path(ck["adapt_config"]["checkpoint"]).with_suffix(".json").read_text())
method = "dp3" if pt.name.startswith("dp3-") else "a3d"
tc = ck["train_config"]
hist = None if adapted else torch.load(run / "last.pt", weights_only=True)["history"]
dataset = f"datasets/{ck['dataset']['name']}/{ck['dataset']['version']}"
card = {"file": pt.name, "method": method, "task": ck["model_config"]["task"],
        "sha256": hashlib.sha256(pt.read_bytes()).hexdigest(), "bytes": pt.stat().st_size,
        "model_config": ck["model_config"], "train_config": {k: v for k, v in tc.items() if k not in ("dataset", "out")},
        "dataset": {**ck["dataset"], "path": dataset}}  # the committed card's folder, not where the run read it


def cost(rows: list[dict]) -> dict:
    """What the steps of `rows` took: measured seconds, core-hours of the CPU steps and the thread
    counts they ran with, GPU minutes of the steps on a GPU (rows record their device since 2026-12-17;
    older rows ran on the CPU)."""
    timed = [r for r in rows if "seconds" in r]
    on_cpu = [r for r in timed if r.get("device", "cpu") == "cpu"]
    on_gpu = [r for r in timed if r.get("device", "cpu") != "cpu"]
    threads = [r.get("threads", tc.get("threads") or None) for r in on_cpu]
    counts: dict[str, int] = {}
    for t in threads:
        counts[str(t or "default")] = counts.get(str(t or "default"), 0) + 1
    known = all(threads)
    return {"training_seconds_measured": round(sum(r["seconds"] for r in timed), 1),
            "steps_without_timing": len(rows) - len(timed),
            "seconds_per_step_median": sorted(r["seconds"] for r in timed)[len(timed) // 2] if timed else None,
            "steps_by_threads": counts,
            "core_hours": round(sum(r["seconds"] * t for r, t in zip(on_cpu, threads)) / 3600, 4) if known else None,
            **({"gpu_minutes": round(sum(r["seconds"] for r in on_gpu) / 60, 2)} if on_gpu else {})}


if method == "dp3":
    card.update(benchmark_version=ck["benchmark_version"], examples=ck["examples"], weights="EMA of the training weights",
                loss_first_100=sum(h["loss"] for h in hist[:100]) / 100,
                loss_last_100=sum(h["loss"] for h in hist[-100:]) / 100, **cost(hist),
                command=f"a3d-bench train --method dp3 --dataset {dataset} --out RUN --steps {tc['steps']} "
                        f"--seed {tc['seed']} --threads {tc.get('threads') or 0}",
                trained_on=f"the 2-core CPU machine (torch {torch.__version__})")
elif adapted:
    acfg, alog = ck["adapt_config"], ck["adapt_log"]
    timed = [r for r in alog if "seconds" in r]
    keep = ("benchmark_version", "validation", "steps_run", "training_seconds_measured", "steps_without_timing",
            "seconds_per_step_median", "steps_by_threads", "core_hours", "command", "trained_on")
    card.update({k: base_card[k] for k in keep if k in base_card})
    off = ck["offline_dataset"]
    own = base_card["sha256"] == card["sha256"]  # the script re-run after it wrote this card: keep what it said
    origin = ck.get("adapted_from") or (base_card["online_adaptation"]["adapted_from"] if own else
                                        {"file": base_card["file"], "sha256": base_card["sha256"]})
    if not own and origin["sha256"] != base_card["sha256"]:
        raise SystemExit(f"{pt} was adapted from sha256 {origin['sha256'][:12]}..., but the card beside "
                         f"{ck['adapt_config']['checkpoint']} is of {base_card['sha256'][:12]}...: restore that card "
                         f"(git) before writing this one")
    card["online_adaptation"] = {
        "adapted_from": origin,
        "config": {k: v for k, v in acfg.items() if k not in ("checkpoint", "dataset", "out")},
        # the file it replayed: with --rebuilt-data a rebuild from this card, another sha256
        "offline_dataset": {**{k: v for k, v in off.items() if k != "path"},
                            "card": f"datasets/{off['name']}/{off['version']}"},
        "rounds_run": len(alog), "episodes": sum(r["episodes"] for r in alog), "fresh_rows": alog[-1]["fresh_rows"],
        "success_of_collected_episodes": round(sum(r["success"] * r["episodes"] for r in alog) /
                                               sum(r["episodes"] for r in alog), 4),
        "seconds_measured": round(sum(r["seconds"] for r in timed), 1), "rounds_without_timing": len(alog) - len(timed),
        "core_hours": round(sum(r["seconds"] * r["threads"] for r in timed) / 3600, 4),
        "command": f"a3d-bench adapt -c {base_card['file']} -d {dataset} -o RUN --rounds {len(alog)} "
                   f"--episodes {acfg['episodes']} --updates {acfg['updates']} --fresh-batch {acfg['fresh_batch']} "
                   f"--offline-batch {acfg['offline_batch']} --lr {acfg['lr']:g} --seed {acfg['seed']}"
                   + (" --rebuilt-data" if acfg.get("rebuilt_data") else "")}
    earlier = (base_card.get("earlier_online_adaptations", []) if own else
               [*base_card.get("earlier_online_adaptations", []), *filter(None, [base_card.get("online_adaptation")])])
    if earlier:  # the model it adapted was itself adapted: its online phases, oldest first
        card["earlier_online_adaptations"] = earlier
else:
    steps = ",".join(str(s) for s in tc["steps"])
    rows = [r for stage in ("scoring", "proposal", "affordance") for r in hist.get(stage, [])]
    card.update(benchmark_version=ck["dataset"].get("benchmark_version"), validation=ck.get("val"),
                steps_run={s: len(hist.get(s, [])) for s in ("scoring", "proposal", "affordance")}, **cost(rows),
                command=f"a3d-bench train --method a3d --dataset {dataset} --out RUN --steps {steps} "
                        f"--seed {tc['seed']}" + (f" --augment-yaw {tc['augment_yaw']:g}" if tc.get("augment_yaw") else ""),
                trained_on=f"the 2-core CPU machine (torch {torch.__version__}), beside other jobs")
pt.with_suffix(".json").write_text(json.dumps(card, indent=1) + "\n")
print(pt.with_suffix(".json"))
