"""DP3 decision time on this CPU: one support decision = the encoder once + 10 DDIM denoising steps
(the paper's inference setting) on 512 base points; 100 steps measured in the same run for the
ratio (what DDIM saves over sampling every training step). Compare ratios, not absolute times
(noisy machines).

    .venv/bin/python benchmarks/dp3.py [--repeats 30] [--threads 2]
"""
from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from a3d_bench.models.dp3 import DP3Config, DP3Policy


def timed(fn, repeats: int) -> float:
    fn()  # warm-up
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return float(np.median(t))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    model = DP3Policy(DP3Config()).eval()
    xyz, state = torch.randn(1, model.cfg.n_points, 3) * 0.2, torch.randn(1, model.cfg.state_inputs) * 0.1
    g = torch.Generator().manual_seed(0)
    t10 = timed(lambda: model.sample(xyz, state, g, 10), args.repeats)
    t100 = timed(lambda: model.sample(xyz, state, g, 100), max(3, args.repeats // 5))
    enc = timed(lambda: model.condition(xyz, state), args.repeats)
    params = sum(p.numel() for p in model.parameters())
    print(f"DP3 ({params / 1e6:.2f} M parameters, {model.cfg.n_points} points, torch {torch.__version__}, "
          f"{args.threads} threads)")
    print(f"  one decision, 10 DDIM steps:  {t10 * 1e3:7.1f} ms  (encoder {enc * 1e3:.1f} ms)")
    print(f"  one decision, 100 DDIM steps: {t100 * 1e3:7.1f} ms  ({t100 / t10:.1f}x the 10-step decision)")


if __name__ == "__main__":
    main()
