"""The results folder of one evaluation: crash-safe as it runs, resumable, never overwritten silently.

Layout (eval/runner.py writes the tables at the end):
    config.json             written first; its `identity` part decides whether a folder can be resumed
    episodes/RRR-EEEEEE.json one file per finished episode (its row and its attempts' rows),
                            written as temp file + fsync + rename, so a killed run (even kill -9)
                            loses at most the episode in flight
    episodes.csv, attempts.csv, summary.json   the tables, rebuilt from the episode files

An existing folder is refused unless the run is resumed with the same identity (`resume=True`)
or replaced (`overwrite=True`). Where a file lies is not part of that identity where its content
is named beside it (a checkpoint's sha256): a run started in one clone resumes in another. A
resumed run keeps config.json as the first run wrote it; where its other fields differ (another
install: `environment`), it appends them to `resumed`, with the number of episodes stored before
it, so that every episode's software stays traceable.
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
from ..atomic import write_text
from ..provenance import CELL


# what an evaluation (and the table runner) writes into its folder: all that --overwrite removes
RESULT_ENTRIES = ("config.json", "episodes", "episodes.csv", "attempts.csv", "episodes.parquet", "attempts.parquet",
                  "summary.json", "recording.json", "not_run.json", "cell-manifest.json")


class ResultsError(ValueError):
    """A results folder that cannot be used as asked (exists, another config, not writable)."""


def to_plain(x):
    """numpy scalars/arrays -> JSON-able Python values."""
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"cannot store {type(x).__name__} in a results file")


def write_atomic(path: Path, text: str) -> None:
    write_text(path, text)


class ResultsStore:
    def __init__(self, out: Path, config: dict, identity: dict, resume: bool = False, overwrite: bool = False):
        """Prepare `out` for a run with `config` (written to config.json) whose resumable part is
        `identity`. Checks that the folder is writable before any episode runs."""
        self.out = Path(out)
        self.episodes_dir = self.out / "episodes"
        existing = self.out / "config.json"
        if resume and overwrite:
            raise ResultsError("--resume and --overwrite exclude each other")
        if self.out.exists() and not self.out.is_dir():
            raise ResultsError(f"--out {self.out} is a file, not a folder")
        if self.out.is_dir() and any(self.out.iterdir()):
            if not existing.exists():  # never delete or mix into a folder that is not ours
                raise ResultsError(f"{self.out} is not empty and holds no a3d-bench results (no config.json); "
                                   f"choose another --out")
            if overwrite:  # only what a run wrote: a user's own files in the folder stay
                for name in RESULT_ENTRIES:
                    p = self.out / name
                    if p.is_dir() and not p.is_symlink():
                        shutil.rmtree(p)
                    elif p.exists() or p.is_symlink():
                        p.unlink()
            elif not resume:
                raise ResultsError(f"{self.out} already holds results{self._describe(existing)}: pass --resume to "
                                   f"continue that run, --overwrite to replace it, or choose another --out")
            else:
                diff = CELL.differences(self._read_identity(existing), identity)  # provenance.CELL's rules
                if diff:
                    raise ResultsError(f"cannot resume {self.out}: it holds a run with another config (differs in "
                                       f"{', '.join(diff[:6])}{' ...' if len(diff) > 6 else ''}); use --overwrite to replace it or another --out")
                config = self._resumed_config(json.loads(existing.read_text()), config)
        try:
            self.episodes_dir.mkdir(parents=True, exist_ok=True)
            write_atomic(self.out / "config.json", json.dumps({**config, "identity": identity}, indent=1,
                                                              default=str))
        except OSError as e:
            raise ResultsError(f"cannot write results to {self.out}: {e.strerror or e}") from e

    def _resumed_config(self, stored: dict, config: dict) -> dict:
        """`stored` (the first run's config.json) with a `resumed` entry for this run where its
        `config` differs outside the identity."""
        plain = json.loads(json.dumps(config, default=str))  # as it reads back
        latest = dict(stored)  # what the last run that stored episodes had
        for entry in stored.get("resumed", []):
            latest.update(entry)
        changed = {k: v for k, v in plain.items() if k not in ("identity", "resumed") and latest.get(k) != v}
        out = {k: v for k, v in stored.items() if k != "identity"}
        if changed:
            out["resumed"] = [*stored.get("resumed", []), {"episodes_stored": len(self.done()), **changed}]
        return out

    @staticmethod
    def _read_identity(path: Path) -> dict:
        try:
            return json.loads(path.read_text())["identity"]
        except (OSError, ValueError, KeyError, TypeError):
            raise ResultsError(f"{path} is not a resumable a3d-bench results config (missing or damaged); "
                               f"use --overwrite to replace the folder or another --out") from None

    @staticmethod
    def _describe(path: Path) -> str:
        try:
            ev = json.loads(path.read_text())["eval"]
            return f" ({ev['method']} on {ev['task']}/{ev['split']})"
        except (OSError, ValueError, KeyError, TypeError):
            return ""

    @staticmethod
    def _name(round_index: int, episode_index: int) -> str:
        return f"{round_index:03d}-{episode_index:06d}.json"

    def done(self) -> dict[tuple[int, int], dict]:
        """(round, episode) -> {"episode": row, "attempts": [rows]} of every finished episode."""
        out = {}
        for p in sorted(self.episodes_dir.glob("*.json")):
            try:
                r, i = (int(x) for x in p.stem.split("-"))
                out[(r, i)] = json.loads(p.read_text())
            except (ValueError, OSError):
                continue  # a stray file: the episode runs again
        return out

    def discard_episodes(self) -> None:
        """Remove every stored episode (a run that measured nothing: eval/runner.EndpointUnreachable)."""
        for p in self.episodes_dir.glob("*.json"):
            p.unlink()

    def write_episode(self, round_index: int, episode_index: int, episode_row: dict, attempt_rows: list[dict]) -> None:
        text = json.dumps({"episode": episode_row, "attempts": attempt_rows}, default=to_plain)
        write_atomic(self.episodes_dir / self._name(round_index, episode_index), text)
