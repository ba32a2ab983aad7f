"""`a3d-bench adapt`: online adaptation (paper, appendix D).

Each round runs `episodes` protocol episodes with the current model on the training split,
turns every attempt into a dataset row (the same `attempt_row` as `generate`), and then makes
`updates` updates of each network in the paper's order on mixed batches of `fresh_batch` rows
collected online (all rounds so far) + `offline_batch` rows of the offline dataset. Fresh rows
are kept as chunk files under OUT/fresh/, the model in OUT/last.pt after every round, so an
interrupted run resumes at the next round with the same fresh data. OUT/model.pt is the result;
OUT/adapt.json the per-round success of the collected episodes, the losses and the round's
seconds (collection and updates) with the torch threads it ran with. A checkpoint trained
with yaw augmentation (`train --augment-yaw`) is fine-tuned with the same turns (training/augment.py).
An adapted checkpoint can be adapted again: a new run from round 0, the earlier runs' records kept
in the checkpoint's `earlier_adaptations`.

The offline dataset must be the file the checkpoint was trained on (its sha256). Data files are not
committed, and a rebuild from the card on other code or packages can differ in a few episodes:
`rebuilt_data=True` (`--rebuilt-data`) accepts a dataset of the same name, version, task, split,
size, catalog and schema but another sha256; the adapted checkpoint records the one it replayed
(`offline_dataset`) beside the one it was trained on (`dataset`).
"""
from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from tqdm.auto import tqdm

from ..seeds import ADAPT_OFFSET, adapt_batch_seed, adaptation_seed
from ..data.samples import attempt_row, read_chunk, write_chunk
from ..digest import sha256_file
from ..errors import ConfigError
from ..training.augment import augment_batch
from ..models.checkpoint import CheckpointError, load_model, save_checkpoint
from ..training.losses import LOSSES, STAGES, network_of, stage_rows
from ..data.store import dataset_identity
from ..training.prepared import COLUMNS, inputs_from_columns, prepare, select_rows
from ..eval.locked_tier import refuse_test_tier

ADAPT_SEED_OFFSET = ADAPT_OFFSET  # seeds.py: disjoint from evaluation and dataset seeds


@dataclass(frozen=True)
class AdaptConfig:
    checkpoint: str
    dataset: str
    out: str
    rounds: int = 10
    episodes: int = 4
    updates: int = 3
    fresh_batch: int = 32
    offline_batch: int = 32
    lr: float = 1e-4
    weight_decay: float = 1e-5
    split: str = "train"
    seed: int = 0
    rebuilt_data: bool = False  # accept a rebuild of the training data with another sha256 (module docstring)

    def __post_init__(self):
        refuse_test_tier(self.split, "online adaptation")
        for k in ("rounds", "episodes", "updates", "fresh_batch", "offline_batch"):
            if getattr(self, k) < 1:
                raise ConfigError(f"adapt: {k} must be >= 1, got {getattr(self, k)}")
        if self.lr <= 0:
            raise ConfigError(f"adapt: lr must be > 0, got {self.lr}")

    def episode_seed(self, round_index: int, i: int) -> int:
        return adaptation_seed(self.seed, round_index, i)


REBUILD_KEYS = ("name", "version", "task", "split", "samples", "catalog_digest", "schema_version")


def check_offline_dataset(ident: dict, trained_on: dict, rebuilt_ok: bool, path: str) -> None:
    """Refuse an offline dataset that is not the checkpoint's training data (module docstring)."""
    if ident["sha256"] == trained_on.get("sha256"):
        return
    if (ident["name"], ident["version"]) != (trained_on.get("name"), trained_on.get("version")):
        raise CheckpointError(f"the checkpoint was trained on dataset {trained_on.get('name')} "
                              f"{trained_on.get('version')}, not on {ident['name']} "
                              f"{ident['version']}; adapt with the dataset it was trained on")
    differ = [k for k in REBUILD_KEYS if ident.get(k) != trained_on.get(k)]
    if rebuilt_ok and not differ:
        return
    why = (f"it differs from that data in {', '.join(differ)}, so it is not a rebuild of it" if differ else
           "if it is a rebuild from the card, pass --rebuilt-data to adapt with it (recorded in the result)")
    raise CheckpointError(
        f"{path} is {ident['name']} {ident['version']} but not the file the checkpoint was trained on "
        f"(sha256 {ident['sha256'][:12]}..., the checkpoint's {str(trained_on.get('sha256'))[:12]}...): a "
        f"rebuild with another code version or other packages makes other data (the manifests' code_version "
        f"and environment say which); adapt with the original data.h5, or: {why}")


ADAPT_KEYS = ("adapt_config", "adapt_log", "offline_dataset", "adapted_from")


def earlier_adaptation_moved(ck: dict) -> dict:
    """An adapted checkpoint as the start of a new adaptation run: its run's config, log and replayed
    dataset move to `earlier_adaptations` (oldest first), so the new run starts at round 0 (read as
    a resume, the old log made a run of no more rounds than the old one do nothing)."""
    earlier = [*ck.get("earlier_adaptations", []), {k: ck.get(k) for k in ADAPT_KEYS}]
    return {**{k: v for k, v in ck.items() if k not in (*ADAPT_KEYS, "adapt_optim")}, "earlier_adaptations": earlier}


def _fresh_columns(chunks: list[Path]) -> dict[str, np.ndarray]:
    cols = [read_chunk(p) for p in chunks]
    return {k: np.concatenate([c[k] for c in cols]) for k in (*COLUMNS, "points")}


def adapt(cfg: AdaptConfig, progress: bool = True) -> Path:
    from ..eval.protocol import run_episode
    from ..tasks.make import make_env
    from ..methods.a3d import A3DSupport

    out = Path(cfg.out)
    fresh_dir = out / "fresh"
    last = out / "last.pt"
    resuming = last.exists()
    model, ck = load_model(last if resuming else Path(cfg.checkpoint))
    if not resuming and "adapt_config" in ck:
        ck = earlier_adaptation_moved(ck)  # adapting an adapted model: a new run with its own rounds
    if not resuming:  # the model this run starts from, by content (its file may be overwritten by the result)
        ck = {**ck, "adapted_from": {"file": Path(cfg.checkpoint).name, "sha256": sha256_file(cfg.checkpoint)}}
    if resuming:
        old = {k: v for k, v in (ck.get("adapt_config") or {}).items() if k != "rounds"}
        new = {k: v for k, v in asdict(cfg).items() if k != "rounds"}
        diff = sorted(k for k in new if old.get(k) != new[k])
        if diff:
            raise CheckpointError(f"{last} belongs to an adaptation run with other settings (differs in {diff}); "
                                  f"use another --out (only --rounds may change on resume)")
    mcfg = model.cfg
    ident = dataset_identity(cfg.dataset)  # checked before prepare writes its cache into out
    check_offline_dataset(ident, ck["dataset"], cfg.rebuilt_data, cfg.dataset)
    offline = prepare(cfg.dataset, mcfg, cache_dir=out, progress=progress)
    fresh_dir.mkdir(parents=True, exist_ok=True)  # only once the inputs checked out: bad input leaves nothing
    log = list(ck.get("adapt_log", []))
    start = len(log)
    opts = {s: torch.optim.Adam(network_of(model, s).parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
            for s in STAGES}
    if ck.get("adapt_optim"):
        for s in STAGES:
            opts[s].load_state_dict(ck["adapt_optim"][s])
    env = make_env(mcfg.task, cfg.split)
    u = env.unwrapped
    method = A3DSupport.from_model(model, ck, seed=cfg.seed)  # the model being adapted, not a file
    n_pts = u.cfg.points_per_part
    yaw = float((ck.get("train_config") or {}).get("augment_yaw", 0.0))
    bar = tqdm(total=cfg.rounds, initial=start, desc="adapt", unit="round", disable=not progress)
    try:
        for r in range(start, cfg.rounds):
            model.eval()
            t0 = time.perf_counter()
            rows, succ = [], 0
            for i in range(cfg.episodes):
                seed = cfg.episode_seed(r, i)
                rec = run_episode(env, method, seed)
                succ += rec.success
                ep_id = r * cfg.episodes + i
                rows += [attempt_row(rec, a, ep_id, "a3d", n_pts, u.cfg) for a in rec.attempts]
            write_chunk(fresh_dir / f"round-{r:04d}.h5", rows, n_pts)
            col = _fresh_columns(sorted(fresh_dir.glob("round-*.h5")))
            fresh_in, fresh_y = inputs_from_columns(col, lambda idx: col["points"][idx], mcfg)
            losses = _update(model, cfg, opts, offline, fresh_in, fresh_y, r, yaw)
            log.append({"round": r, "episodes": cfg.episodes, "success": succ / cfg.episodes,
                        "fresh_rows": int(len(fresh_y["reward"])), **losses,
                        "seconds": round(time.perf_counter() - t0, 2), "threads": torch.get_num_threads()})
            _save(last, model, ck, cfg, log, opts, ident)
            bar.update(1)
            bar.set_postfix(success=f"{succ / cfg.episodes:.2f}")
    finally:
        bar.close()
        env.close()
    final = out / "model.pt"
    _save(final, model, ck, cfg, log, None, ident)
    (out / "adapt.json").write_text(json.dumps({"config": asdict(cfg), "rounds": log}, indent=1))
    return final


def _update(model, cfg: AdaptConfig, opts, offline, fresh_in, fresh_y, round_index: int, yaw: float = 0.0) -> dict:
    losses = {}
    all_off = torch.arange(len(offline))
    all_fresh = torch.arange(len(fresh_y["reward"]))
    for si, stage in enumerate(STAGES):
        net = network_of(model, stage)
        off_rows = stage_rows(stage, offline.targets, all_off)
        fr_rows = stage_rows(stage, fresh_y, all_fresh) if len(all_fresh) else all_fresh
        for k in range(cfg.updates):
            g = torch.Generator().manual_seed(adapt_batch_seed(cfg.seed, round_index, si, k))
            parts_x, parts_y = [], []
            for rows, n, x_all, y_all in ((fr_rows, cfg.fresh_batch, fresh_in, fresh_y),
                                          (off_rows, cfg.offline_batch, offline.inputs, offline.targets)):
                if len(rows) == 0:
                    continue
                px, py = select_rows(x_all, y_all, rows[torch.randint(len(rows), (n,), generator=g)])
                parts_x.append(px)
                parts_y.append(py)
            if not parts_x:
                continue
            x = {key: torch.cat([p[key] for p in parts_x]) for key in parts_x[0]}
            y = {key: torch.cat([p[key] for p in parts_y]) for key in parts_y[0]}
            x = augment_batch(x, yaw, g, model.cfg)
            model.eval()
            net.train()
            loss, _ = LOSSES[stage](model, x, y, g)
            opts[stage].zero_grad(set_to_none=True)
            loss.backward()
            opts[stage].step()
            losses[f"{stage}_loss"] = float(loss.detach())
    model.eval()
    return losses


def _save(path: Path, model, ck: dict, cfg: AdaptConfig, log: list, opts, offline: dict) -> None:
    payload = {k: v for k, v in ck.items() if k not in ("format", "format_version", "model", "optim", "sched",
                                                        "adapt_optim")}
    payload.update(model=model.state_dict(), adapt_config=asdict(cfg), adapt_log=log, offline_dataset=offline,
                   adapt_optim={s: o.state_dict() for s, o in opts.items()} if opts else None)
    save_checkpoint(path, payload)

