"""Fault injection for the crash-safety tests: a deterministic kill point instead of polling.

With `A3D_BENCH_KILL_AFTER=N` in its environment, a long job SIGKILLs its own process group
(workers included, no clean-up: what `kill -9` from outside does) right after it has durably
written unit N of its work: the N-th stored evaluation episode, the N-th dataset chunk, the N-th
training checkpoint of this run. The point depends on work done, not on timing, so a test that
kills a run mid-way can neither miss the window on a fast machine nor wait on a slow one. Unset
(always, outside the tests), `unit_written` does nothing.
"""
from __future__ import annotations

import os
import signal

KILL_AFTER_ENV = "A3D_BENCH_KILL_AFTER"


def unit_written(n_written: int) -> None:
    """Call after a unit of work is on disk; `n_written` counts the units written so far."""
    at = os.environ.get(KILL_AFTER_ENV)
    if at and n_written >= int(at):
        os.killpg(os.getpgid(0), signal.SIGKILL)
