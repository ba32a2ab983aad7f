"""Wall-clock timers wrapped around library methods, for the benchmarks that split a trial into
phases (trials.py, trial_profile.py): `timed(clock, label, f)` returns `f` adding its run time to
`clock[label]`; `patch(owner, attr, clock, label)` installs one on a class or module and returns
what `restore` puts back."""
from __future__ import annotations

import time
from collections.abc import Callable, MutableMapping


def timed(clock: MutableMapping[str, float], label: str, f: Callable) -> Callable:
    def wrapper(*args, **kwargs):
        t = time.perf_counter()
        try:
            return f(*args, **kwargs)
        finally:
            clock[label] = clock.get(label, 0.0) + time.perf_counter() - t
    return wrapper


def patch(owner, attr: str, clock: MutableMapping[str, float], label: str) -> tuple:
    original = getattr(owner, attr)
    setattr(owner, attr, timed(clock, label, original))
    return owner, attr, original


def restore(saved: list[tuple]) -> None:
    for owner, attr, original in reversed(saved):
        setattr(owner, attr, original)
