"""The locked test tier: cells on the test furniture are made only by a final run, and every final
run leaves a line in a committed ledger (docs/protocol.md, "Tiers and the locked test tier").

A final run (`a3d-bench benchmark --final --requested-by WHO --reason WHY`) appends one line per
method to the ledger (leaderboard/v1.0/test-ledger.jsonl): the run's id, date, the method with its
source, per-task revision and checkpoint sha256, the code commit, the benchmark and catalog
versions, the cells, who asked and why. Only then do its test cells run, each `evaluate` checking
that its run id and method are in the ledger. A second final run of a method on the same
checkpoints is refused unless a reason is given (`--again-because`), which its line keeps; a final
run that was stopped before its cells finished continues under its own id (a `continues` line, on
the same code commit only), not as a second run; a final run of some of the tasks of an earlier one
on the same model is a second run too. Everything else refuses the test tier: `evaluate --split test`, data
generation, online adaptation, selection, the probes and the calibration scripts. Re-running a
stored test cell with its own method and settings (eval/reproduce.py) measures nothing new and is
allowed.
"""
from __future__ import annotations

import json
import subprocess
import sys
import time
import uuid
from dataclasses import dataclass
from pathlib import Path

from ..errors import ConfigError
from ..repo_paths import CHECKOUT_ROOT, shown_path

LOCKED_SPLIT = "test"
# the committed ledger of a source checkout; an installed a3d-bench has none (None): a final run
# there names its ledger (--ledger PATH), never one inside site-packages
DEFAULT_LEDGER: Path | None = (CHECKOUT_ROOT / "leaderboard" / "v1.0" / "test-ledger.jsonl"
                               if CHECKOUT_ROOT is not None else None)
NO_LEDGER = ("a final run records itself in the test-tier ledger, which a source checkout commits "
             "(leaderboard/v1.0/test-ledger.jsonl); this a3d-bench is an installed package: give the ledger "
             "to append to with --ledger PATH (or run from a checkout)")
FINAL_COMMAND = "a3d-bench benchmark --final --methods METHOD --requested-by WHO --reason WHY"


class TestTierLocked(ConfigError):
    """A use of the test tier outside a final run, or a final run the ledger does not allow."""

    __test__ = False  # not a pytest test class


@dataclass(frozen=True)
class TierAccess:
    """Leave to touch the test tier: a final run's id (checked against the ledger), or the re-run of
    a stored cell with its own method and settings."""

    kind: str             # "final" | "reproduce"
    run_id: str = ""
    ledger: str = ""      # the ledger's path (final)

    def __post_init__(self):
        if self.kind not in ("final", "reproduce"):
            raise ConfigError(f"unknown tier access {self.kind!r}; valid: final, reproduce")


def refuse_test_tier(split: str, what: str) -> None:
    """Raise TestTierLocked when `split` is the test tier: `what` (a probe, a selection, data
    generation ...) never reads it."""
    if split == LOCKED_SPLIT:
        raise TestTierLocked(f"{what} on the {LOCKED_SPLIT} tier is refused: the test tier is locked "
                             f"(docs/protocol.md, 'Tiers and the locked test tier'); decide on train and validation. "
                             f"The test tier is run once per shipped method, by a final run that the ledger records: "
                             f"{FINAL_COMMAND}")


def exit_if_test_tier(split: str, what: str) -> None:
    """A script's refusal of the test tier (probes/): refuse_test_tier's message on stderr and exit
    status 2, as the command line's refusals, without a traceback."""
    try:
        refuse_test_tier(split, what)
    except TestTierLocked as e:
        print(f"error: {e}", file=sys.stderr)
        raise SystemExit(2) from None


def check_access(split: str, method: str, access: TierAccess | None) -> None:
    """An evaluation of `method` on `split`: refused on the test tier without leave; a final run's
    leave must be in its ledger for this method."""
    if split != LOCKED_SPLIT:
        return
    if access is None:
        refuse_test_tier(split, f"evaluating {method}")
    if access.kind == "reproduce":
        return
    entries = [e for e in read_ledger(Path(access.ledger)) if e.get("run_id") == access.run_id]
    if not any(e.get("method") == method for e in entries):
        raise TestTierLocked(f"final run {access.run_id!r} of {method} is not in the ledger {access.ledger}: a final "
                             f"run is opened by `a3d-bench benchmark --final`, which writes its ledger line first")


def read_ledger(path: Path) -> list[dict]:
    path = Path(path)
    if not path.exists():
        return []
    out = []
    for i, line in enumerate(path.read_text().splitlines(), 1):
        if line.strip():
            try:
                out.append(json.loads(line))
            except ValueError as e:
                raise TestTierLocked(f"{path} line {i} is not JSON ({e}): the ledger is append-only, mend it by "
                                     f"hand from its git history") from None
    return out


def final_runs(path: Path) -> dict[str, int]:
    """{method: number of final runs} in the ledger (continuations not counted)."""
    counts: dict[str, int] = {}
    for e in read_ledger(path):
        if not e.get("continues"):
            counts[e["method"]] = counts.get(e["method"], 0) + 1
    return counts


def code_commit() -> dict:
    """The checkout's commit and whether it has uncommitted changes (unknown outside a git checkout)."""
    if CHECKOUT_ROOT is None:
        return {"commit": "unknown", "dirty": None}
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=CHECKOUT_ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=CHECKOUT_ROOT,
                                    capture_output=True, text=True, check=True).stdout.strip())
        return {"commit": head, "dirty": dirty}
    except (OSError, subprocess.CalledProcessError):
        return {"commit": "unknown", "dirty": None}


def _relative(path: Path) -> str:
    """The results folder as the ledger names it: repository-relative, or its name only (the
    committed ledger names no machine's absolute path)."""
    shown = shown_path(path)
    return shown if not Path(shown).is_absolute() else Path(path).name


def _shares_a_model(entry: dict, info: dict) -> bool:
    """Whether a ledger line ran the method on any task with the same revision and checkpoint as
    `info` would (a final run of fewer tasks is not a new model)."""
    old_r, old_c = entry.get("revisions") or {}, entry.get("checkpoints") or {}
    new_r, new_c = info.get("revisions") or {}, info.get("checkpoints") or {}
    return any(t in old_r and old_r[t] == new_r[t] and old_c.get(t) == new_c.get(t) for t in new_r)


def open_final_run(methods: dict[str, dict], cells: dict[str, list[str]], out: Path, requested_by: str, reason: str,
                   again_because: str | None = None, ledger: Path | None = DEFAULT_LEDGER,
                   unfinished: dict[str, bool] | None = None) -> TierAccess:
    """Write the ledger lines of a final run and return its leave. `methods`: {method: {"source",
    "revisions": {task: n}, "checkpoints": {task: sha256 or None}, ...}}; `cells`: {method: [cell
    names]}; `unfinished`: {method: whether any of its cells in `out` is not finished}. Refused:
    no requester or reason; a method already run on the same checkpoints (unless `again_because`),
    except the continuation of its own unfinished run into the same folder."""
    if not requested_by.strip() or not reason.strip():
        raise TestTierLocked("a final run needs --requested-by (who asks) and --reason (why now): the ledger keeps both")
    if not ledger:
        raise TestTierLocked(NO_LEDGER)
    ledger = Path(ledger)
    past = read_ledger(ledger)
    where = _relative(out)
    run_id = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime()) + "-" + uuid.uuid4().hex[:6]
    lines, continued = [], set()
    now_code = code_commit()
    for method, info in methods.items():
        same = [e for e in past if e.get("method") == method and not e.get("continues")
                and _shares_a_model(e, info)]
        last = same[-1] if same else None
        if last and (unfinished or {}).get(method) and last.get("out") == where and not again_because:
            if (last.get("code") or {}).get("commit") != now_code["commit"]:
                raise TestTierLocked(f"{method}'s final run {last['run_id']} would continue on other code "
                                     f"({now_code['commit'][:12]}; the run began on "
                                     f"{str((last.get('code') or {}).get('commit'))[:12]}): give --again-because "
                                     f"to make it a second final run")
            continued.add(last["run_id"])
            lines.append({**last, "continues": last["run_id"], "code": now_code, "requested_by": requested_by,
                          "reason": reason, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())})
            continue
        if same and not again_because:
            first = same[0]
            raise TestTierLocked(f"{method} had its final run on these checkpoints already ({first['run_id']}, "
                                 f"{first['date']}, asked by {first['requested_by']}: {first['reason']!r}); a second "
                                 f"final run needs a reason (--again-because), and both stay published")
        lines.append({"run_id": run_id, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "method": method,
                      **info, "code": now_code, "cells": cells.get(method, []), "out": where,
                      "requested_by": requested_by, "reason": reason,
                      **({"again_because": again_because, "earlier_runs": [e["run_id"] for e in same]} if same else {})})
    if len(continued) > 1 or (continued and len(continued) != len(lines)):
        raise TestTierLocked("this final run would continue one earlier run for some methods and start another for "
                             "others: continue the unfinished run with the same methods, or start a new one")
    ledger.parent.mkdir(parents=True, exist_ok=True)
    with open(ledger, "a") as f:
        for line in lines:
            f.write(json.dumps(line, sort_keys=True, default=str) + "\n")
    return TierAccess("final", next(iter(continued)) if continued else run_id, str(ledger))
