"""Plain helpers that tests in several tiers share (tests/ is on sys.path through the rootdir's
conftest.py, as for episodes.py and sizes.py): `from helpers import nominal_overrides`. conftest.py
holds only fixtures and hooks."""
from __future__ import annotations

from pathlib import Path


def nominal_overrides(task: str) -> dict:
    """Task overrides under which the heuristic's static rule holds: every hidden parameter at its
    nominal value, and for screw a loose thread (at the nominal torque the v0.3 screw needs more
    than the 8 N press, by design: pressing alone must not win across the hidden torque range)."""
    return {"hidden": "none", **({"strength_scale": 0.6} if task == "screw" else {})}


def alive(pid: int) -> bool:
    """Whether process `pid` is still running (Linux /proc): gone or an unreaped zombie is not."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state != "Z"  # an unreaped zombie has exited
