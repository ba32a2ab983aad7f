"""The versioned part catalog on disk: build (deterministic), load, verify and query.

Which catalog a process uses: `Catalog.load(root)`, else the folder named by the environment
variable A3D_CATALOG (`a3d-bench --catalog DIR ...` sets it for the command and its workers, as
ManiSkill's MS_ASSET_DIR does for its assets), else the shipped default under assets/.

Layout under a catalog root:
    catalog.json            schema/catalog versions, splits, parts (with file hashes), assemblies
    meshes/<part>.obj       visual mesh of each part
    collision/<part>-<i>.obj  convex hull of each prism primitive (boxes/cylinders/spheres are native)
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..digest import sha256_file
from ..repo_paths import CHECKOUT_ROOT, assets_root
from .editions import TIER_NAMES, get_edition
from .furniture import get_furniture_type
from .meshes import obj_bytes, part_mesh, prism_mesh
from .spec import TASK_CATEGORIES, AssemblySpec, CatalogError, PartSpec, Primitive

SCHEMA_VERSION = "1.0"  # catalog 1.1.0's; catalog 2.0.0 writes 1.1 (adds variant_seed and each assembly's tier)
CATALOG_VERSION = "2.0.0"  # the default catalog's version (benchmark 1.0; 1.1.0 was benchmark 0.3/0.4's)
# where each published catalog lives (`a3d-bench assets build --catalog-version V` rebuilds it in a
# checkout): the checkout's assets/catalogs/V, or the installed wheel's copy of it (repo_paths.py)
PUBLISHED_ROOTS = {v: assets_root() / "catalogs" / v for v in ("1.1.0", "2.0.0")}
DEFAULT_ROOT = PUBLISHED_ROOTS[CATALOG_VERSION]  # the shipped default catalog
CATALOG_ENV = "A3D_CATALOG"
SPLITS: dict[str, dict[str, list[str]]] = get_edition(CATALOG_VERSION).splits()
# the tiers: train (data and training), validation (every selection and diagnosis; catalog 2.0.0
# has it), test (the locked tier: eval/locked_tier.py)
SPLIT_NAMES = TIER_NAMES


def default_root() -> Path:
    """The catalog a process uses when none is passed: $A3D_CATALOG, else the shipped default."""
    env = os.environ.get(CATALOG_ENV)
    return Path(env) if env else DEFAULT_ROOT


# task_digest() of every earlier catalog release (computed from its catalog.json), so a record that
# names only a catalog version (datasets and checkpoints made before catalog 1.1.0) can be checked
CATALOG_HISTORY: dict[str, dict[str, str]] = {
    "1.0.0": {"screw": "3899dd24d836236a", "push": "c0ed9555dbc169b7", "pull": "c0ed9555dbc169b7",
              "pickup": "af7b4699edc76ba7"},
}


class CatalogMismatch(CatalogError):
    """A dataset, checkpoint or run made on other catalog content than the one loaded."""


def generate_specs(version: str = CATALOG_VERSION, variant_seed: int | None = None
                   ) -> tuple[list[PartSpec], list[AssemblySpec]]:
    """Parts and assemblies of catalog `version`: its types' listed variants, or (catalog 2) n
    variants per type drawn with `variant_seed` (default: the edition's published seed)."""
    edition = get_edition(version)
    seed = edition.seed(variant_seed)
    parts, assemblies = [], []
    for name in edition.types():
        ftype = get_furniture_type(name)
        variants = None if edition.draws is None else ftype.draw_variants(seed, edition.draws[name])
        p, a = ftype.generate_all(variants)
        parts += p
        assemblies += a
    ids = [p.id for p in parts]
    if len(set(ids)) != len(ids):
        raise CatalogError("duplicate part ids in generators")
    return parts, assemblies


def _part_json(part: PartSpec, files: dict[str, str]) -> dict[str, Any]:
    lo, hi = part.bounds()
    return {
        "id": part.id, "furniture_type": part.furniture_type, "role": part.role, "params": part.params,
        "primitives": [p.to_json() for p in part.primitives],
        "dimensions": [round(float(x), 6) for x in hi - lo], "density": part.density,
        "mass": round(float(part.mass), 6), "friction": part.friction, "color": list(part.color),
        "files": files,
    }


def build_catalog(root: Path | None = None, version: str = CATALOG_VERSION, variant_seed: int | None = None) -> Path:
    """Write catalog `version`'s meshes and catalog.json under root (default: where that version is
    published); the same code and seed always write the same bytes."""
    edition = get_edition(version)
    if root is None and CHECKOUT_ROOT is None:
        raise CatalogError(f"catalog {version} is published in a source checkout's assets/; this a3d-bench is an "
                           f"installed package, whose shipped catalog is not rebuilt in place: give the folder "
                           f"to write (--out DIR) and use it with --catalog DIR")
    root = Path(root) if root is not None else PUBLISHED_ROOTS[version]
    if root.exists() and (root / "catalog.json").exists():
        old = json.loads((root / "catalog.json").read_text())
        if old.get("catalog_version") != version:
            raise CatalogError(f"{root} holds catalog {old.get('catalog_version')}; building catalog {version} there "
                               f"would mix two catalogs' files: choose an empty folder (--out)")
    parts, assemblies = generate_specs(version, variant_seed)
    header = {"schema_version": edition.schema_version, "catalog_version": version, "splits": edition.splits()}
    if edition.draws is None:
        return write_catalog(root, parts, assemblies, header)
    stale = _stale_files(root, parts)
    for f in stale:  # a rebuild with another seed: the other seed's files go, nothing else is touched
        f.unlink()

    def tier(a: AssemblySpec) -> dict[str, str]:
        return {"tier": edition.tier_of(a.tasks[0], a.furniture_type)}
    return write_catalog(root, parts, assemblies, header | {"variant_seed": edition.seed(variant_seed)}, tier)


def mesh_rel(part_id: str) -> str:
    """A part's visual mesh, relative to the catalog root."""
    return f"meshes/{part_id}.obj"


def collision_rel(part_id: str, index: int) -> str:
    """The convex hull of a part's prism primitive `index`, relative to the catalog root."""
    return f"collision/{part_id}-{index}.obj"


def _stale_files(root: Path, parts: list[PartSpec]) -> list[Path]:
    """Mesh files under root that the parts being written will not write (left from another build)."""
    keep = {mesh_rel(p.id) for p in parts} | {
        collision_rel(p.id, i) for p in parts for i, q in enumerate(p.primitives) if q.kind == "prism"}
    return [f for sub in ("meshes", "collision") if (root / sub).exists()
            for f in sorted((root / sub).glob("*.obj")) if f"{sub}/{f.name}" not in keep]


def write_catalog(root: Path, parts: list[PartSpec], assemblies: list[AssemblySpec],
                  header: dict[str, Any], assembly_extra=None) -> Path:
    """Write each part's meshes and a catalog.json of `header` + parts + assemblies under root.
    `assembly_extra(assembly) -> dict` adds fields to an assembly's entry (catalog 2: its tier)."""
    root = Path(root)
    (root / "meshes").mkdir(parents=True, exist_ok=True)
    (root / "collision").mkdir(parents=True, exist_ok=True)
    part_entries = []
    for part in parts:
        files = {}
        rel = mesh_rel(part.id)
        (root / rel).write_bytes(obj_bytes(part_mesh(part)))
        files[rel] = sha256_file(root / rel)
        for i, prim in enumerate(part.primitives):
            if prim.kind == "prism":
                rel = collision_rel(part.id, i)
                (root / rel).write_bytes(obj_bytes(prism_mesh(prim.polygon, prim.size[0], prim.pos)))
                files[rel] = sha256_file(root / rel)
        part_entries.append(_part_json(part, files))
    entries = [a.to_json() | (assembly_extra(a) if assembly_extra else {}) for a in assemblies]
    doc = dict(header) | {"parts": part_entries, "assemblies": entries}
    path = root / "catalog.json"
    path.write_text(json.dumps(doc, indent=1, sort_keys=True, default=float) + "\n")
    return path


@dataclass(frozen=True)
class Catalog:
    root: Path
    schema_version: str
    catalog_version: str
    parts: dict[str, PartSpec]
    files: dict[str, dict[str, str]]
    assemblies: dict[str, AssemblySpec]
    splits: dict[str, dict[str, list[str]]]
    variant_seed: int | None = None  # catalog 2: the seed its variants were drawn with

    @classmethod
    def load(cls, root: Path | str | None = None) -> "Catalog":
        root = Path(root) if root is not None else default_root()
        path = root / "catalog.json"
        if not path.exists():
            if CHECKOUT_ROOT is None and root == DEFAULT_ROOT:
                raise CatalogError(f"no catalog at {path}: this installed a3d-bench lacks its shipped files "
                                   f"(the package data a3d_bench_assets); reinstall it from a checkout "
                                   f"(`pip install .`), or build one with `a3d-bench assets build --out DIR` "
                                   f"and pass --catalog DIR")
            raise CatalogError(f"no catalog at {path}; run `a3d-bench assets build` first")
        doc = json.loads(path.read_text())
        major = str(doc.get("schema_version", "?")).split(".")[0]
        if major != SCHEMA_VERSION.split(".")[0]:
            raise CatalogError(f"{path}: catalog schema {doc.get('schema_version')!r} is incompatible with "
                               f"this code's {SCHEMA_VERSION}; rebuild with `a3d-bench assets build`")
        parts, files = {}, {}
        for e in doc["parts"]:
            parts[e["id"]] = PartSpec(e["id"], e["furniture_type"], e["role"], e["params"],
                                      tuple(Primitive.from_json(p) for p in e["primitives"]), e["density"],
                                      e["friction"], tuple(e["color"]))
            files[e["id"]] = e["files"]
        assemblies = {a["id"]: AssemblySpec.from_json(a) for a in doc["assemblies"]}
        cat = cls(root, doc["schema_version"], doc["catalog_version"], parts, files, assemblies, doc["splits"],
                  doc.get("variant_seed"))
        for a in doc["assemblies"]:  # catalog 2 records each assembly's tier: it must agree with the splits
            if "tier" in a and a["tier"] != cat.tier(a["id"]):
                raise CatalogError(f"{path}: assembly {a['id']} is recorded in tier {a['tier']!r} but its type "
                                   f"{a['furniture_type']} is in {cat.tier(a['id'])!r}; rebuild the catalog")
        return cat

    def part(self, part_id: str) -> PartSpec:
        if part_id not in self.parts:
            raise CatalogError(f"unknown part id {part_id!r}; valid: {', '.join(sorted(self.parts))}")
        return self.parts[part_id]

    def assembly(self, assembly_id: str) -> AssemblySpec:
        if assembly_id not in self.assemblies:
            raise CatalogError(f"unknown assembly {assembly_id!r}; valid: {', '.join(sorted(self.assemblies))}")
        return self.assemblies[assembly_id]

    def mesh_path(self, part_id: str) -> Path:
        return self.root / mesh_rel(self.part(part_id).id)

    def collision_path(self, part_id: str, index: int) -> Path:
        return self.root / collision_rel(part_id, index)

    def furniture_types(self) -> list[str]:
        return sorted({p.furniture_type for p in self.parts.values()})

    def tier(self, assembly_id: str) -> str | None:
        """The tier (train / validation / test) of an assembly's furniture type for its tasks."""
        a = self.assembly(assembly_id)
        for task in a.tasks:
            for tier, types in self.splits.get(task, {}).items():
                if a.furniture_type in types:
                    return tier
        return None

    def split_assemblies(self, task: str, split: str) -> list[AssemblySpec]:
        """Assemblies of `task` whose furniture type is in the task's `split` (sorted by id)."""
        if task not in self.splits:
            raise CatalogError(f"unknown task category {task!r}; valid: {', '.join(TASK_CATEGORIES)}")
        if split not in SPLIT_NAMES:
            raise CatalogError(f"unknown split {split!r}; valid: {', '.join(SPLIT_NAMES)}")
        types = set(self.splits[task].get(split, []))
        return sorted((a for a in self.assemblies.values() if task in a.tasks and a.furniture_type in types),
                      key=lambda a: a.id)

    def task_digest(self, task: str) -> str:
        """A short sha256 of everything in this catalog that a `task` episode can depend on: the task's
        splits, its assemblies (couplings, poses) and their parts' geometry and materials. It is equal
        across catalog versions that left the task alone (catalog 1.1.0 added push/pull/pick-up
        furniture and left screw as in 1.0.0), so a screw dataset stays usable, a push one does not."""
        if task not in self.splits:
            raise CatalogError(f"unknown task category {task!r}; valid: {', '.join(TASK_CATEGORIES)}")
        assemblies = [a for s in SPLIT_NAMES for a in self.split_assemblies(task, s)]
        part_ids = sorted({p for a in assemblies for p in (a.base_part, a.operated_part) if p is not None})
        parts = [{"id": p.id, "furniture_type": p.furniture_type, "role": p.role, "density": p.density,
                  "friction": p.friction, "primitives": [q.to_json() for q in p.primitives]}
                 for p in (self.parts[i] for i in part_ids)]
        doc = {"splits": self.splits[task], "assemblies": [a.to_json() for a in assemblies], "parts": parts}
        return hashlib.sha256(json.dumps(doc, sort_keys=True, default=float).encode()).hexdigest()[:16]

    def check_record(self, task: str, catalog_version: str | None, catalog_digest: str | None,
                     what: str) -> None:
        """Refuse `what` (a dataset, checkpoint, run) made on other `task` content than this catalog's.
        Records before catalog 1.1.0 name only a version: its digest comes from CATALOG_HISTORY."""
        digest = catalog_digest or CATALOG_HISTORY.get(str(catalog_version), {}).get(task)
        if digest is None and catalog_version == self.catalog_version:
            return
        here = self.task_digest(task)
        if digest is None:
            raise CatalogMismatch(f"{what} records catalog {catalog_version!r} and no digest of its {task} "
                                  f"content, so it cannot be checked against catalog {self.catalog_version}; "
                                  f"regenerate it with this catalog")
        if digest != here:
            raise CatalogMismatch(f"{what} was made on catalog {catalog_version} whose {task} furniture differs "
                                  f"from this catalog {self.catalog_version} ({task} digest {digest} vs {here}): "
                                  f"its episodes are other assemblies. Regenerate it with this catalog, or use "
                                  f"the a3d-bench release that ships catalog {catalog_version}")

    def verify(self) -> list[str]:
        """Problems found: missing files or files whose sha256 differs from the catalog."""
        problems = []
        for pid, fs in sorted(self.files.items()):
            for rel, digest in sorted(fs.items()):
                path = self.root / rel
                if not path.exists():
                    problems.append(f"{rel}: missing (part {pid})")
                elif sha256_file(path) != digest:
                    problems.append(f"{rel}: sha256 mismatch (part {pid}): catalog {digest[:12]}, file {sha256_file(path)[:12]}")
        return problems


def tier_table(cat: Catalog) -> list[dict[str, Any]]:
    """Per task and tier: the number of assemblies and, per furniture type, its assemblies."""
    rows = []
    for task in TASK_CATEGORIES:
        for tier in SPLIT_NAMES:
            asms = cat.split_assemblies(task, tier)
            if not asms and tier not in cat.splits.get(task, {}):
                continue
            types: dict[str, int] = {t: 0 for t in cat.splits[task].get(tier, [])}
            for a in asms:
                types[a.furniture_type] += 1
            rows.append({"task": task, "tier": tier, "assemblies": len(asms), "types": types})
    return rows


TIERS_BEGIN = "<!-- tiers: generated by `a3d-bench assets tiers --markdown`; do not edit by hand -->"
TIERS_END = "<!-- tiers: end -->"


def tier_markdown(cat: Catalog) -> str:
    """The tier table of a catalog as markdown: per task, each tier's types with their assemblies."""
    rows = tier_table(cat)
    lines = [f"Catalog {cat.catalog_version}" + ("" if cat.variant_seed is None else f", variant seed {cat.variant_seed}")
             + f": {len(cat.parts)} parts, {len(cat.assemblies)} assemblies, {len(cat.furniture_types())} types.", "",
             "| task | " + " | ".join(dict.fromkeys(r["tier"] for r in rows)) + " |",
             "|---|" + "---|" * len(dict.fromkeys(r["tier"] for r in rows))]
    for task in dict.fromkeys(r["task"] for r in rows):
        cells = [f"{r['assemblies']}: " + ", ".join(f"{t} {n}" for t, n in r["types"].items())
                 for r in rows if r["task"] == task]
        lines.append(f"| {task} | " + " | ".join(cells) + " |")
    return f"{TIERS_BEGIN}\n" + "\n".join(lines) + f"\n{TIERS_END}"
