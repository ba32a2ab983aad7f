"""Your cells against published ones (`a3d-bench compare`): for every results folder below `runs`,
the published cells of the same task and split (e.g. leaderboard/v0.3/cells), each difference
paired by episode seed, with its interval over the shared assemblies (the cluster bootstrap the
published table uses, clusters.py: significant where it leaves out 0) and the episode-level
exact McNemar beside it (significance.py).

Two cells are comparable only under one protocol: the same task config, episodes per round,
rounds, base seed (hence the same episode seeds), catalog and benchmark version. A pair that
differs in any of those is refused with the fields named, never compared on a subset.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from . import stored_files
from .clusters import format_p, paired_cluster_comparison
from .significance import episodes_of, paired_comparison, wilson_interval

# what must agree for two cells to be compared (keys of config.json's identity; eval.* flattened)
PROTOCOL_KEYS = ("eval.task", "eval.split", "eval.episodes", "eval.rounds", "eval.seed", "eval.task_overrides",
                 "task_config", "catalog_version", "catalog_digest", "benchmark_version")


class CompareError(ValueError):
    """Cells that cannot be compared (none found, or under another protocol): names the fields."""


@dataclass(frozen=True)
class StoredCell:
    folder: Path
    method: str
    task: str
    split: str
    identity: dict

    def protocol(self) -> dict:
        ev = self.identity.get("eval", {})
        out = {f"eval.{k}": ev.get(k) for k in ("task", "split", "episodes", "rounds", "seed", "task_overrides")}
        out.update({k: self.identity.get(k) for k in PROTOCOL_KEYS if not k.startswith("eval.")})
        return out


def stored_cells(root: str | Path) -> list[StoredCell]:
    """Every finished results folder below `root` (summary.json beside a config.json with an identity)."""
    cells = []
    for summary in stored_files(root, "summary.json"):
        try:
            ident = json.loads((summary.parent / "config.json").read_text())["identity"]
            ev = ident["eval"]
        except (OSError, ValueError, KeyError, TypeError):
            continue
        cells.append(StoredCell(summary.parent, ev["method"], ev["task"], ev["split"], ident))
    return cells


def protocol_differences(a: StoredCell, b: StoredCell) -> list[str]:
    pa, pb = a.protocol(), b.protocol()
    return sorted(k for k in PROTOCOL_KEYS if json.dumps(pa.get(k), sort_keys=True) != json.dumps(pb.get(k), sort_keys=True))


def compare(runs: str | Path, against: str | Path, methods: tuple[str, ...] | None = None) -> pd.DataFrame:
    """One row per (your cell, published cell of its task and split): success rates with their 95 %
    Wilson intervals, the paired difference, discordant episodes and the exact McNemar p-value.
    `methods` restricts the published side (default: every published method). Raises CompareError
    when nothing can be compared or a published cell of the same task and split ran another protocol."""
    mine = stored_cells(runs)
    theirs = stored_cells(against)
    if not mine:
        raise CompareError(f"no finished results folder (summary.json + config.json) below {runs}")
    if not theirs:
        raise CompareError(f"no published cell below {against}")
    rows = []
    for m in mine:
        peers = [t for t in theirs if (t.task, t.split) == (m.task, m.split) and (not methods or t.method in methods)
                 and t.folder.resolve() != m.folder.resolve()]
        if not peers:
            raise CompareError(f"{m.folder}: no published cell for task {m.task!r}, split {m.split!r} below {against}")
        mine_eps = episodes_of(m.folder)
        for t in peers:
            diff = protocol_differences(m, t)
            if diff:
                pm, pt = m.protocol(), t.protocol()
                raise CompareError(f"{m.folder} and {t.folder} ran under different protocols (differ in "
                                   + ", ".join(f"{k}: {pm.get(k)!r} vs {pt.get(k)!r}" for k in diff)
                                   + "); re-run yours with the published settings (a3d-bench evaluate --episodes "
                                     f"{pt.get('eval.episodes')} --rounds {pt.get('eval.rounds')} --seed "
                                     f"{pt.get('eval.seed')}) to compare")
            their_eps = episodes_of(t.folder)
            c = paired_comparison(mine_eps, their_eps)
            k = paired_cluster_comparison(mine_eps, their_eps)
            lo, hi = wilson_interval(round(c.a_success * c.pairs), c.pairs)
            tlo, thi = wilson_interval(round(c.b_success * c.pairs), c.pairs)
            rows.append({"task": m.task, "split": m.split, "method": m.method, "published": t.method,
                         "pairs": c.pairs, "success": 100 * c.a_success, "ci": (100 * lo, 100 * hi),
                         "published_success": 100 * c.b_success, "published_ci": (100 * tlo, 100 * thi),
                         "difference": 100 * c.difference, "only_yours": c.a_only, "only_published": c.b_only,
                         "difference_ci": (100 * k.low, 100 * k.high), "assemblies": k.assemblies,
                         "p_value": k.p_value, "significant": k.significant,
                         "mcnemar_p": c.p_value, "mcnemar_significant": c.significant, "folder": str(m.folder)})
    return pd.DataFrame(rows)


def to_markdown(table: pd.DataFrame) -> str:
    lines = ["| task | split | yours | published | assemblies | pairs | yours % [95 % CI] | published % [95 % CI] | "
             "difference [95 % interval over assemblies] | p (assemblies) | significant | only yours | only published "
             "| p (exact McNemar) |",
             "|---|---|---|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|"]
    for _, r in table.iterrows():
        lo, hi = r["difference_ci"]
        lines.append(f"| {r['task']} | {r['split']} | {r['method']} | {r['published']} | {r['assemblies']} | "
                     f"{r['pairs']} | {r['success']:.1f} [{r['ci'][0]:.1f}, {r['ci'][1]:.1f}] | "
                     f"{r['published_success']:.1f} [{r['published_ci'][0]:.1f}, {r['published_ci'][1]:.1f}] | "
                     f"{r['difference']:+.1f} [{lo:.1f}, {hi:.1f}] | {format_p(r['p_value'])} | "
                     f"{'yes' if r['significant'] else 'no'} | {r['only_yours']} | {r['only_published']} | "
                     f"{r['mcnemar_p']:.3g} |")
    return "\n".join(lines) + ("\n\nPaired by episode seed: the same furniture, pose and hidden parameters for both. "
                               "Significant: the 95 % interval of the difference over the shared assemblies (a "
                               "cluster bootstrap, 10,000 resamples) leaves out 0; the exact McNemar beside it "
                               "treats the episodes as independent, which episodes of one assembly are not.")
