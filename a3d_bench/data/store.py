"""The finished dataset on disk: merging chunks into data.h5, the manifest, the card, validation.

data.h5: one dataset per schema field, first axis = sample, chunked (64 samples) and gzip
compressed; attributes: schema_version, config (json), code_version, catalog_version, catalog_digest
(the task's content in the catalog: Catalog.task_digest), task, split.
manifest.json: counts, success ratio, sizes, the sha256 of data.h5 and the installed packages that
made it (`environment`).
"""
from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from ..atomic import atomic_path, write_text
from .. import __version__, benchmark_of, benchmark_version
from ..digest import sha256_file
from ..provenance import DATASET
from ..package_versions import package_versions
from ..parts.catalog import Catalog
from .chunks import finished_chunks
from .episode_digests import episode_digests
from .samples import STR_DTYPE, read_chunk
from .schema import FIELDS, HIDDEN_PREFIX, SCHEMA_VERSION, STR, DatasetError, check_compatible, hidden_field, row_fields

CHUNK_ROWS = 64


def finalize(cfg, chunk_dir: Path) -> Path:
    """Merge the chunks (episode order, exactly cfg.samples rows) into data.h5, then manifest and card."""
    done = finished_chunks(chunk_dir)
    cols: dict[str, list] | None = None
    fields = FIELDS
    n, i = 0, 0
    skipped = []  # episodes without an observation (workflows/generate.py episode_rows): 0-row chunks
    while n < cfg.samples:
        if i not in done:
            raise DatasetError(f"episode {i} is missing from {chunk_dir}: re-run the same command to resume")
        if done[i][0] == 0:
            skipped.append(i)
            i += 1
            continue
        data = read_chunk(done[i][2])
        if cols is None:  # the hidden labels of the task, as the first chunk has them
            fields = row_fields(data)
            cols = {f.name: [] for f in fields}
        take = min(len(data["attempt"]), cfg.samples - n)
        for k in cols:
            cols[k].append(data[k][:take])
        n += take
        i += 1
    d = cfg.dataset_dir
    with atomic_path(d / "data.h5") as tmp, h5py.File(tmp, "w") as f:
        for fld in fields:
            arr = np.concatenate(cols[fld.name])
            kw = dict(chunks=(min(CHUNK_ROWS, len(arr)),) + arr.shape[1:], compression="gzip", compression_opts=4)
            if fld.dtype == STR:
                f.create_dataset(fld.name, data=arr.astype(object), dtype=STR_DTYPE, **kw)
            else:
                f.create_dataset(fld.name, data=arr.astype(fld.dtype), **kw)
        f.attrs["schema_version"] = SCHEMA_VERSION
        f.attrs["config"] = json.dumps(cfg.identity(), sort_keys=True)
        f.attrs["code_version"] = __version__
        f.attrs["benchmark_version"] = benchmark_version(cfg.task)
        catalog = Catalog.load()
        f.attrs["catalog_version"] = catalog.catalog_version
        f.attrs["catalog_digest"] = catalog.task_digest(cfg.task)
        f.attrs["task"], f.attrs["split"] = cfg.task, cfg.split
        if skipped:  # only when there are any: a dataset without skips keeps its bytes and sha256
            f.attrs["skipped_episodes"] = json.dumps(skipped)
    write_manifest(d)
    write_card(d)
    return d / "data.h5"


def _counts(f: h5py.File) -> dict:
    succ = f["success"][...]
    ep = f["episode_id"][...]
    ft = f["furniture_type"][...].astype(str)
    return {"samples": int(len(succ)), "episodes": int(len(np.unique(ep))), "successes": int(succ.sum()),
            "success_ratio": float(succ.mean()) if len(succ) else 0.0,
            "samples_by_furniture": {k: int(v) for k, v in zip(*np.unique(ft, return_counts=True))},
            "samples_by_sampler": {k: int(v) for k, v in zip(*np.unique(f["sampler"][...].astype(str),
                                                                         return_counts=True))}}


def write_manifest(d: Path) -> dict:
    """manifest.json from data.h5 (with each episode's row count and digest, `episode_digests`), with
    the packages of the process that wrote it (`environment`:
    outside data.h5 and its sha256, so that the same data made on another install keeps its hash,
    and a rebuild that does not match can be traced to the packages that differ)."""
    path = d / "data.h5"
    with h5py.File(path, "r") as f:
        man = {"schema_version": str(f.attrs["schema_version"]), "code_version": str(f.attrs["code_version"]),
               "catalog_version": str(f.attrs["catalog_version"]), "task": str(f.attrs["task"]),
               "split": str(f.attrs["split"]), "config": json.loads(f.attrs["config"]), **_counts(f),
               "points_per_part": int(f["points"].shape[2])}
        man["benchmark_version"] = str(f.attrs.get("benchmark_version", benchmark_of(man["code_version"])))
        if "catalog_digest" in f.attrs:  # datasets before catalog 1.1.0 name only the version
            man["catalog_digest"] = str(f.attrs["catalog_digest"])
        # each episode's rows and digest: a rebuild of the first episodes is checked against them
        # without the data file (workflows/rebuild_check.py)
        man["episode_digests"] = episode_digests(f)
        if "skipped_episodes" in f.attrs:  # episode indices without an observation (finalize)
            man["skipped_episodes"] = json.loads(f.attrs["skipped_episodes"])
    man.update(bytes=path.stat().st_size, bytes_per_sample=path.stat().st_size / max(1, man["samples"]),
               sha256=sha256_file(path), file="data.h5", environment=package_versions())
    write_text(d / "manifest.json", json.dumps(man, indent=1, sort_keys=True))
    return man


def reproduce_command(config: dict, version: str) -> str:
    """The `a3d-bench generate` command that rebuilds a dataset from its generate config, every
    setting that changes the data included (sampler, its weight, seed, task overrides)."""
    parts = ["a3d-bench generate", f"--task {config['task']}", f"--split {config['split']}",
             f"--samples {config['samples']}", f"--sampler {config['sampler']}"]
    if config["sampler"] == "hybrid":
        parts.append(f"--random-weight {config['random_weight']}")
        settings = DATASET.read(config)  # a setting the set predates is at its default: not passed
        for added in DATASET.added:
            (name,) = added.path
            if settings[name] != added.default:
                parts.append(f"--{name.replace('_', '-')} {settings[name]}")
    parts.append(f"--seed {config['seed']}")
    if config.get("name"):  # the name is recorded in the file: passing a default name changes its bytes
        parts.append(f"--name {config['name']}")
    parts.append(f"--version {version}")
    for k, v in sorted((config.get("task_overrides") or {}).items()):
        parts.append(f"--set {k}={json.dumps(v) if not isinstance(v, str) else v}")
    return " ".join(parts)


def write_card(d: Path) -> None:
    man = json.loads((d / "manifest.json").read_text())
    c = man["config"]
    lines = [f"# {c['name'] or d.parent.name} {d.name}", "",
             f"A3D support-interaction dataset for the **{man['task']}** task, **{man['split']}** split, "
             f"generated by a3d-bench {man['code_version']} (catalog {man['catalog_version']}, schema "
             f"{man['schema_version']}).", "",
             f"- samples (support attempts): {man['samples']} in {man['episodes']} episodes; "
             f"successes {man['successes']} ({100 * man['success_ratio']:.1f} %)"
             + (f"; episodes skipped, their start scene hiding a part from every camera: "
                f"{', '.join(map(str, man['skipped_episodes']))}" if man.get("skipped_episodes") else ""),
             f"- sampler: {c['sampler']} (random weight {c['random_weight']}"
             + (f", side weight {c['side_weight']}" if c.get("side_weight") else "")
             + (f", random tilt <= {c['random_max_tilt']} deg" if c.get("random_max_tilt") is not None else "")
             + (f", face weight {c['face_weight']}" if c.get("face_weight") else "")
             + (f", face top band {c['face_top_band']}" if c.get("face_top_band") else "")
             + f"); seed {c['seed']}",
             f"- samples by furniture type: {man['samples_by_furniture']}",
             f"- samples by sampler: {man['samples_by_sampler']}",
             f"- size: {man['bytes'] / 1e6:.2f} MB ({man['bytes_per_sample'] / 1e3:.1f} kB per sample); "
             f"sha256 {man['sha256']}", "",
             f"Format: docs/dataset.md. Reproduce (a3d-bench {man['code_version']}, any number of workers "
             f"gives the same sha256): `{reproduce_command(c, d.name)}`."]
    if "environment" in man:  # manifests before 0.3.0.dev0's last change do not record it
        env = man["environment"]
        lines += ["", "Made with " + ", ".join(f"{k} {v}" for k, v in env.items()) + ". A physics or numerics "
                  "package of another version can change the data (and its sha256): install these to rebuild it "
                  "bit for bit."]
    (d / "README.md").write_text("\n".join(lines) + "\n")


def resolve(path: Path) -> Path:
    """A dataset folder (holding data.h5) from a folder or a data.h5 path."""
    p = Path(path)
    if p.is_file() and p.suffix == ".h5":
        p = p.parent
    if not (p / "data.h5").exists():
        if (p / "manifest.json").exists():
            raise DatasetError(f"no data.h5 in {p}: only its card and manifest are here (data files are not "
                               f"committed); rebuild it with the command in {p / 'README.md'}")
        raise DatasetError(f"no data.h5 in {p}")
    return p


def read_manifest(d: Path) -> dict:
    d = resolve(d)
    if not (d / "manifest.json").exists():
        raise DatasetError(f"{d} has no manifest.json (an unfinished or copied dataset?): re-run generate "
                           f"to finish it")
    man = json.loads((d / "manifest.json").read_text())
    check_compatible(man.get("schema_version", "?"), str(d / "manifest.json"))
    return man


def validate(path: Path) -> list[str]:
    """Problems found (empty = valid): manifest and hash, schema, shapes, dtypes, NaNs, context refs."""
    d = resolve(path)
    man = read_manifest(d)
    problems = []
    digest = sha256_file(d / "data.h5")
    if digest != man["sha256"]:
        problems.append(f"data.h5 sha256 {digest[:12]} differs from the manifest's {man['sha256'][:12]}")
    try:
        f = h5py.File(d / "data.h5", "r")
    except OSError as e:
        return problems + [f"data.h5 cannot be opened: {e}"]
    with f:
        check_compatible(str(f.attrs.get("schema_version", "?")), str(d / "data.h5"))
        try:
            problems += _check_contents(f, man)
        except (OSError, KeyError, ValueError) as e:  # damaged chunks fail to decompress
            problems.append(f"data.h5 is corrupt: {e}")
    return problems


def _check_contents(f: h5py.File, man: dict) -> list[str]:
    problems: list[str] = []
    n = man["samples"]
    npts = man["points_per_part"]
    version = str(f.attrs.get("schema_version", SCHEMA_VERSION))
    fields = [fld for fld in FIELDS if fld.required_in(version) or fld.name in f]
    fields += [hidden_field(k) for k in sorted(f) if k.startswith(HIDDEN_PREFIX)]
    for fld in fields:
        if fld.name not in f:
            problems.append(f"missing field {fld.name}")
            continue
        ds = f[fld.name]
        want = (n,) + tuple(npts if s == "N" else s for s in fld.shape)
        if ds.shape != want:
            problems.append(f"{fld.name}: shape {ds.shape}, expected {want}")
        if fld.dtype != STR:
            if ds.dtype != np.dtype(fld.dtype):
                problems.append(f"{fld.name}: dtype {ds.dtype}, expected {fld.dtype}")
            elif ds.dtype.kind == "f" and not np.all(np.isfinite(ds[...])):
                problems.append(f"{fld.name}: contains NaN or inf")
    if not problems:
        ep, at = f["episode_id"][...], f["attempt"][...]
        first = at == 0
        prev_ok = np.r_[True, (ep[1:] == ep[:-1]) & (at[1:] == at[:-1] + 1)]
        bad = np.where(~(first | prev_ok))[0]
        if len(bad):
            problems.append(f"context references broken at samples {bad[:5].tolist()} (attempt k must follow "
                            f"attempt k-1 of the same episode)")
        r = f["reward"][...]
        if np.any((r < 0) | (r > 1)):
            problems.append("reward outside [0, 1]")
        if int(f["success"][...].sum()) != man["successes"]:
            problems.append("success count differs from the manifest")
        problems += _check_labels(f, (man.get("config") or {}).get("task_config"))
    return problems


# float32 storage rounds a motion at a threshold either way: a label contradicts its row only beyond this
LABEL_SLACK = 1e-5


def _check_labels(f: h5py.File, task_config: dict | None) -> list[str]:
    """Each row's success label and reward against what the row records, with the dataset's own task
    config (tasks/attempt.py score_attempt): a success must be valid, within both motion thresholds
    and complete; a valid, complete, still attempt must be one; the reward must follow g_d and g_c."""
    if not task_config:
        return []  # a dataset from before the resolved task config was recorded: nothing to check against
    t, r = float(task_config["max_translation"]), float(task_config["max_rotation"])
    need = 1.0 - float(task_config["goal_tolerance"])
    valid, success = f["valid"][...], f["success"][...]
    mt, mr, gc = (f[k][...].astype(np.float64) for k in ("max_translation", "max_rotation", "goal_completion"))
    outside = (mt > t * (1 + LABEL_SLACK)) | (mr > r * (1 + LABEL_SLACK)) | (gc < need - LABEL_SLACK)
    inside = (mt < t * (1 - LABEL_SLACK)) & (mr < r * (1 - LABEL_SLACK)) & (gc > need + LABEL_SLACK)
    problems = []
    wrong = np.flatnonzero((success & (~valid | outside)) | (~success & valid & inside))
    if len(wrong):
        problems.append(f"success labels contradict their rows at samples {wrong[:5].tolist()} ({len(wrong)} in all; "
                        f"thresholds {t} m / {r} deg, goal >= {need:g} from the dataset's task config)")
    g_d = np.maximum(mt / t, mr / r)
    want = np.clip(1.0 - (float(task_config["reward_alpha"]) * g_d + float(task_config["reward_beta"]) * (1.0 - gc)),
                   0.0, 1.0)
    want[~valid] = 0.0
    off = np.flatnonzero(np.abs(f["reward"][...].astype(np.float64) - want) > 1e-4)
    if len(off):
        problems.append(f"rewards differ from r = clip(1 - (alpha g_d + beta g_c), 0, 1) of their rows at samples "
                        f"{off[:5].tolist()} ({len(off)} in all)")
    return problems


def list_datasets(root: Path) -> list[dict]:
    out = []
    for man_path in sorted(Path(root).glob("*/*/manifest.json")):
        man = json.loads(man_path.read_text())
        out.append({"name": man_path.parent.parent.name, "version": man_path.parent.name, "task": man["task"],
                    "split": man["split"], "samples": man["samples"], "success_ratio": man["success_ratio"],
                    "schema_version": man["schema_version"], "path": str(man_path.parent),
                    "has_data": (man_path.parent / "data.h5").exists()})
    return out


def dataset_identity(path) -> dict:
    """What a trained model records about its dataset (name, version, sha256, schema, task, split,
    catalog, benchmark version, path), from the dataset folder's manifest."""
    d = resolve(Path(path))
    man = read_manifest(d)
    cfg = man.get("config", {})
    return {"name": cfg.get("name") or f"a3d-{man['task']}-{man['split']}", "version": cfg.get("version", ""),
            "sha256": man["sha256"], "schema_version": man["schema_version"], "task": man["task"],
            "split": man["split"], "samples": man["samples"], "catalog_version": man.get("catalog_version"),
            "catalog_digest": man.get("catalog_digest"), "code_version": man.get("code_version"),
            "benchmark_version": man.get("benchmark_version") or benchmark_of(man.get("code_version")),
            "path": str(d)}


def verify_dataset(ident: dict) -> None:
    """Refuse a dataset whose data file is missing or differs from its manifest (sha256, schema,
    shapes, NaNs, context references: store.validate) before anything trains on it; the prepared
    cache is keyed by the manifest, so a damaged file would otherwise train on stale data or crash
    halfway."""
    d = Path(ident["path"])
    if not (d / "data.h5").exists():
        raise DatasetError(f"dataset {ident['name']} {ident['version']} at {d} has no data.h5 (only its card and "
                           f"manifest are committed): rebuild it with the command in {d / 'README.md'}")
    try:
        problems = validate(d)
    except (OSError, DatasetError) as e:
        problems = [str(e)]
    if problems:
        raise DatasetError(f"dataset {ident['name']} {ident['version']} at {d} failed verification: "
                           f"{'; '.join(problems)}. Rebuild it with the command in {d / 'README.md'}, or inspect "
                           f"it with `a3d-bench dataset validate {d}`")
