"""Does this install make a published dataset's data? Rebuild its first episodes and compare.

A dataset's data.h5 (0.3-0.5 GB) is not committed; its card and manifest are, and the manifest
lists every episode's row count and digest (data/episode_digests.py). `check_rebuild` regenerates
the first `episodes` episodes from the manifest's own generate config (the same seed, sampler,
weights and task overrides; only the number of rows differs, which no episode depends on) into a
scratch folder and compares their digests with the manifest's, episode by episode: minutes instead
of the hours a whole rebuild takes, and a mismatch names the first episode that differs.
"""
from __future__ import annotations

import dataclasses
import json
import tempfile
from pathlib import Path

import h5py

from ..data.episode_digests import compare, episode_digests, rows_of
from ..data.schema import DatasetError, check_compatible
from ..provenance import DATASET
from .generate import GenerateConfig, generate


def config_from_manifest(man: dict, samples: int, out: str) -> GenerateConfig:
    """The GenerateConfig a manifest's `config` was made with, for `samples` rows into `out`."""
    cfg = DATASET.read(man["config"])  # the settings a published set predates, at their defaults
    known = {f.name for f in dataclasses.fields(GenerateConfig)}
    kwargs = {k: v for k, v in cfg.items() if k in known and k not in ("samples", "out", "workers")}
    return GenerateConfig(**kwargs, samples=samples, out=out, workers=1)


def check_rebuild(path: Path, episodes: int = 5, workers: int = 1, progress: bool = False) -> dict:
    """{dataset, episodes, rows, matches, problems}: the first `episodes` episodes of the dataset at
    `path` (its card and manifest suffice) regenerated here and compared with its manifest."""
    d = Path(path).parent if Path(path).is_file() else Path(path)
    if not (d / "manifest.json").is_file():
        raise DatasetError(f"{d} holds no manifest.json: give a dataset's folder (NAME/VERSION, as datasets/ holds "
                           f"the published cards)")
    man = json.loads((d / "manifest.json").read_text())
    check_compatible(man.get("schema_version", "?"), str(d / "manifest.json"))
    stored = man.get("episode_digests")
    if not stored:
        raise DatasetError(f"{d}/manifest.json lists no episode digests (made before they were recorded): only a "
                           f"whole rebuild can be checked, with `a3d-bench dataset validate` on its data.h5")
    if episodes < 1 or episodes > len(stored):
        raise DatasetError(f"--episodes must be in [1, {len(stored)}] (the episodes {d} holds), got {episodes}")
    from ..parts.catalog import Catalog

    task = man["config"]["task"]
    here = Catalog.load().task_digest(task)
    if man.get("catalog_digest") and man["catalog_digest"] != here:
        raise DatasetError(f"{d} was made on {task}'s catalog digest {man['catalog_digest']}, this install's is {here} "
                           f"(catalog {man.get('catalog_version', '?')} then): rebuild it on its catalog "
                           f"(`a3d-bench --catalog DIR ...`), or at its code version")
    rows = rows_of(stored, episodes)
    with tempfile.TemporaryDirectory() as tmp:
        cfg = dataclasses.replace(config_from_manifest(man, rows, tmp), workers=workers)
        built = generate(cfg, progress=progress)
        with h5py.File(built / "data.h5", "r") as f:
            rebuilt = episode_digests(f)
    problems = compare(stored, rebuilt, episodes)
    return {"dataset": f"{man['config'].get('name') or d.parent.name} {man['config'].get('version', d.name)}",
            "episodes": episodes, "rows": rows, "matches": not problems, "problems": problems}


def format_check(result: dict) -> str:
    return json.dumps(result, indent=1)
