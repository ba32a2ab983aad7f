"""Write the card (JSON beside it) of a shipped DP3 checkpoint: what it is, what it was trained on
and with which command. Usage: .venv/bin/python scripts/dp3_card.py assets/checkpoints/dp3-TASK.pt RUN_DIR"""
from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import torch

pt, run = Path(sys.argv[1]), Path(sys.argv[2])
ck = torch.load(pt, weights_only=True)
last = torch.load(run / "last.pt", weights_only=True)
tc = ck["train_config"]
hist = last["history"]
card = {
    "file": pt.name, "method": "dp3", "task": ck["model_config"]["task"],
    "sha256": hashlib.sha256(pt.read_bytes()).hexdigest(), "bytes": pt.stat().st_size,
    "benchmark_version": ck["benchmark_version"], "model_config": ck["model_config"],
    "train_config": {k: v for k, v in tc.items() if k not in ("dataset", "out")},
    "dataset": ck["dataset"], "examples": ck["examples"],
    "weights": "EMA of the training weights",
    "loss_first_100": sum(h["loss"] for h in hist[:100]) / 100, "loss_last_100": sum(h["loss"] for h in hist[-100:]) / 100,
    "command": f"a3d-bench train --method dp3 --dataset datasets/{ck['dataset']['name']}/{ck['dataset']['version']} "
               f"--out RUN --steps {tc['steps']} --seed {tc['seed']} --threads 1",
    "trained_on": "the 2-core CPU machine (torch CPU), single thread",
}
pt.with_suffix(".json").write_text(json.dumps(card, indent=1) + "\n")
print(pt.with_suffix(".json"))
