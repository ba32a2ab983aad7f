"""Model selection by the benchmark's one rule (docs/protocol.md, "Selection"), fixed before any
benchmark-1.0 model was trained: a candidate and the incumbent run on the same episodes of the
validation tier (base seed SELECTION_SEED, one round of SELECTION_EPISODES per task); the candidate
is chosen when its mean success over the tasks compared is higher, a tie broken by the mean
first-attempt success, a tie on both keeping the incumbent. The test tier is refused. Each
contender's cells are a `benchmark` run of their own (resumable, stale-checked) under
OUT/candidate/ and OUT/incumbent/; the decision, every figure and the paired comparisons over
assemblies (for information: they do not decide) go to OUT/selection.json and OUT/selection.md.
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

from ..errors import ConfigError
from .locked_tier import refuse_test_tier
from .results_store import write_atomic

SELECTION_TIER = "validation"
SELECTION_SEED = 2000      # disjoint from the table's base seed 0 and the v0.3 selections' 1000
SELECTION_EPISODES = 100
SELECTION_TIERS = ("validation", "train")  # train: only where a catalog has no validation tier (tests)


@dataclass(frozen=True)
class Contender:
    method: str
    method_kwargs: dict = field(default_factory=dict)


@dataclass(frozen=True)
class SelectionConfig:
    out: str
    tasks: tuple[str, ...]
    candidate: Contender
    incumbent: Contender
    split: str = SELECTION_TIER
    episodes: int = SELECTION_EPISODES
    seed: int = SELECTION_SEED
    workers: int = 2

    def __post_init__(self):
        object.__setattr__(self, "tasks", tuple(self.tasks))
        refuse_test_tier(self.split, "model selection")
        if self.split not in SELECTION_TIERS:
            raise ConfigError(f"selection runs on {SELECTION_TIER} (or train where a catalog has no validation "
                              f"tier), got {self.split!r}")
        if self.candidate == self.incumbent:
            raise ConfigError("the candidate and the incumbent are the same method with the same arguments")


def _cells(cfg: SelectionConfig, who: str, c: Contender, progress: bool):
    from .benchmark import BenchmarkConfig, run_benchmark

    bc = BenchmarkConfig(str(Path(cfg.out) / who), (c.method,), cfg.tasks, (cfg.split,), cfg.episodes, 1, cfg.seed,
                         cfg.workers, {c.method: dict(c.method_kwargs)} if c.method_kwargs else {})
    df = run_benchmark(bc, progress=progress)
    bad = df[df["state"] != "done"]
    if len(bad):
        raise ConfigError(f"the {who}'s cells did not all finish: "
                          + "; ".join(f"{r.task}: {r.state} {getattr(r, 'reason', '')}" for r in bad.itertuples()))
    return {t: Path(bc.out) / f"{t}-{cfg.split}-{c.method}" for t in cfg.tasks}


def decide(candidate: dict[str, dict], incumbent: dict[str, dict]) -> dict:
    """The rule on per-task figures ({task: {"success", "first_attempt"}}, fractions)."""
    mean = lambda d, k: round(sum(v[k] for v in d.values()) / len(d), 9)  # noqa: E731  (no float-noise ties)
    cs, is_ = mean(candidate, "success"), mean(incumbent, "success")
    cf, if_ = mean(candidate, "first_attempt"), mean(incumbent, "first_attempt")
    if cs != is_:
        chosen, by = ("candidate" if cs > is_ else "incumbent"), "mean success"
    elif cf != if_:
        chosen, by = ("candidate" if cf > if_ else "incumbent"), "mean first-attempt success (success tied)"
    else:
        chosen, by = "incumbent", "a tie on both: the incumbent stays"
    return {"chosen": chosen, "decided_by": by, "candidate_mean_success": cs, "incumbent_mean_success": is_,
            "candidate_mean_first_attempt": cf, "incumbent_mean_first_attempt": if_}


def run_selection(cfg: SelectionConfig, progress: bool = True) -> dict:
    from ..results.cell import read_cell
    from ..results.clusters import paired_cluster_comparison

    from ..parts.catalog import Catalog

    catalog = Catalog.load()
    empty = [t for t in cfg.tasks if not catalog.split_assemblies(t, cfg.split)]
    if empty:
        raise ConfigError(f"catalog {catalog.catalog_version} has no {cfg.split} furniture for {', '.join(empty)}: "
                          f"selection runs on the validation tier, which benchmark 1.0's catalog adds")
    folders = {who: _cells(cfg, who, c, progress) for who, c in (("candidate", cfg.candidate),
                                                                  ("incumbent", cfg.incumbent))}
    figures, paired = {"candidate": {}, "incumbent": {}}, {}
    for t in cfg.tasks:
        eps = {}
        for who in figures:
            cell = read_cell(folders[who][t])
            eps[who] = cell.episodes
            figures[who][t] = {"success": cell.summary["success_mean"],
                               "first_attempt": cell.summary["first_attempt_success"]}
        k = paired_cluster_comparison(eps["candidate"], eps["incumbent"])
        paired[t] = {"difference": k.difference, "interval": [k.low, k.high], "p": k.p_value,
                     "assemblies": k.assemblies}
    result = {"config": json.loads(json.dumps(asdict(cfg), default=str)), **decide(figures["candidate"],
                                                                                  figures["incumbent"]),
              "per_task": figures, "paired_over_assemblies": paired}
    out = Path(cfg.out)
    write_atomic(out / "selection.json", json.dumps(result, indent=1))
    write_atomic(out / "selection.md", selection_markdown(result))
    return result


def selection_markdown(r: dict) -> str:
    c = r["config"]
    name = lambda x: x["method"] + (f" ({', '.join(f'{k}={v}' for k, v in x['method_kwargs'].items())})"  # noqa: E731
                                    if x["method_kwargs"] else "")
    lines = [f"# Selection on {c['split']}: {r['chosen']} chosen", "",
             f"Candidate {name(c['candidate'])} against incumbent {name(c['incumbent'])}; base seed {c['seed']}, "
             f"{c['episodes']} episodes per task, the same episodes for both. Rule (docs/protocol.md): the higher mean "
             f"success, ties by first-attempt success, else the incumbent. Decided by: {r['decided_by']}.", "",
             "| task | candidate % (first) | incumbent % (first) | difference [95 % interval over assemblies] |",
             "|---|---:|---:|---:|"]
    for t in c["tasks"]:
        a, b, p = r["per_task"]["candidate"][t], r["per_task"]["incumbent"][t], r["paired_over_assemblies"][t]
        lo, hi = p["interval"]
        lines.append(f"| {t} | {100 * a['success']:.1f} ({100 * a['first_attempt']:.1f}) | {100 * b['success']:.1f} "
                     f"({100 * b['first_attempt']:.1f}) | {100 * p['difference']:+.1f} [{100 * lo:.1f}, {100 * hi:.1f}] |")
    lines.append(f"| mean | {100 * r['candidate_mean_success']:.1f} ({100 * r['candidate_mean_first_attempt']:.1f}) | "
                 f"{100 * r['incumbent_mean_success']:.1f} ({100 * r['incumbent_mean_first_attempt']:.1f}) | |")
    return "\n".join(lines) + "\n"
