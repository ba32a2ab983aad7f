"""Training curves: a PNG (matplotlib, headless) and a Rerun recording of scalars, both rewritten
from the full history so that a resumed run still yields one complete set of curves."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import rerun as rr  # noqa: E402


def write_curves(out: Path, history: dict[str, list[dict]]) -> None:
    stages = [s for s, h in history.items() if h]
    if not stages:
        return
    fig, axes = plt.subplots(1, len(stages), figsize=(4.5 * len(stages), 3.4), squeeze=False)
    for ax, stage in zip(axes[0], stages):
        h = history[stage]
        ax.plot([r["step"] for r in h], [r["loss"] for r in h], lw=0.7, alpha=0.6, label="train")
        v = [r for r in h if "val_loss" in r]
        if v:
            ax.plot([r["step"] for r in v], [r["val_loss"] for r in v], "o-", ms=3, label="validation")
        ax.set_title(f"{stage} loss")
        ax.set_xlabel("step")
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    tmp = Path(out) / "curves.tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(Path(out) / "curves.png")
    rec = rr.RecordingStream("a3d-train")
    rec.save(str(Path(out) / "training.rrd"))
    offset = 0
    for stage in history:
        for r in history[stage]:
            rec.set_time("step", sequence=offset + int(r["step"]))
            rec.log(f"train/{stage}/loss", rr.Scalars(float(r["loss"])))
            if "val_loss" in r:
                rec.log(f"val/{stage}/loss", rr.Scalars(float(r["val_loss"])))
        offset += len(history[stage])
    rec.flush()
