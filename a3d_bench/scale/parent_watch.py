"""Worker processes that end when the process that started them is gone.

A driver killed by SIGTERM or SIGKILL (a closed session, `kill`, a CI timeout) runs no `finally`
and no atexit hook, so its spawned workers (benchmark cells, generation chunks, the progress
queue's manager) would compute on as orphans, holding the cores and writing results nobody reads.
A worker that calls `die_with_parent()` first ends with its parent; what it had stored stays, and
the next run resumes from it as after any interruption.

On Linux the kernel does it (prctl PR_SET_PDEATHSIG): a thread that polls the parent is not enough,
since a worker inside a long C call that holds the GIL (SAPIEN building a scene) would not run it
for tens of seconds (measured: 18.6 s). Elsewhere that polling thread is the fallback.
"""
from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time

POLL_S = 1.0  # the fallback's polling period (s)
PR_SET_PDEATHSIG = 1  # linux/prctl.h


def die_with_parent(poll_s: float = POLL_S) -> None:
    """End this process (SIGKILL) as soon as its parent process exits."""
    parent = os.getppid()
    if sys.platform.startswith("linux") and _pdeathsig(signal.SIGKILL):
        if os.getppid() != parent:  # the parent died before the kernel was asked
            os._exit(1)
        return

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(poll_s)
        os._exit(1)

    threading.Thread(target=watch, name="die-with-parent", daemon=True).start()


def _pdeathsig(sig: int) -> bool:
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False
