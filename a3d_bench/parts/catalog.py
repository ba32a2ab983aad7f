"""The versioned part catalog on disk: build (deterministic), load, verify and query.

Layout under the assets root:
    catalog.json            schema/catalog versions, splits, parts (with file hashes), assemblies
    meshes/<part>.obj       visual mesh of each part
    collision/<part>-<i>.obj  convex hull of each prism primitive (boxes/cylinders/spheres are native)
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..digest import sha256_file
from .furniture import furniture_types, get_furniture_type
from .meshes import obj_bytes, part_mesh, prism_mesh
from .spec import TASK_CATEGORIES, AssemblySpec, CatalogError, PartSpec, Primitive

SCHEMA_VERSION = "1.0"
CATALOG_VERSION = "1.1.0"
DEFAULT_ROOT = Path(__file__).resolve().parents[2] / "assets"
SPLITS: dict[str, dict[str, list[str]]] = {
    "screw": {"train": ["desk"], "test": ["square_table", "round_table", "stool", "chair", "lamp"]},
    "push": {"train": ["drawer"], "test": ["cabinet", "dresser", "wardrobe"]},
    "pull": {"train": ["drawer"], "test": ["cabinet", "dresser", "peg_block", "wardrobe"]},
    "pickup": {"train": ["basket"], "test": ["bucket", "box", "cask"]},
}
# the tiers: train (data and training), validation (every selection and diagnosis; catalog 1.1 has
# none, benchmark 1.0 adds it), test (the locked tier: eval/locked_tier.py)
SPLIT_NAMES = ("train", "validation", "test")
# task_digest() of every earlier catalog release (computed from its catalog.json), so a record that
# names only a catalog version (datasets and checkpoints made before catalog 1.1.0) can be checked
CATALOG_HISTORY: dict[str, dict[str, str]] = {
    "1.0.0": {"screw": "3899dd24d836236a", "push": "c0ed9555dbc169b7", "pull": "c0ed9555dbc169b7",
              "pickup": "af7b4699edc76ba7"},
}


class CatalogMismatch(CatalogError):
    """A dataset, checkpoint or run made on other catalog content than the one loaded."""


def generate_specs() -> tuple[list[PartSpec], list[AssemblySpec]]:
    parts, assemblies = [], []
    for name in furniture_types():
        p, a = get_furniture_type(name).generate_all()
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


def build_catalog(root: Path = DEFAULT_ROOT) -> Path:
    """Write meshes and catalog.json under root; the same code always writes the same bytes."""
    root = Path(root)
    (root / "meshes").mkdir(parents=True, exist_ok=True)
    (root / "collision").mkdir(parents=True, exist_ok=True)
    parts, assemblies = generate_specs()
    part_entries = []
    for part in parts:
        files = {}
        rel = f"meshes/{part.id}.obj"
        (root / rel).write_bytes(obj_bytes(part_mesh(part)))
        files[rel] = sha256_file(root / rel)
        for i, prim in enumerate(part.primitives):
            if prim.kind == "prism":
                rel = f"collision/{part.id}-{i}.obj"
                (root / rel).write_bytes(obj_bytes(prism_mesh(prim.polygon, prim.size[0], prim.pos)))
                files[rel] = sha256_file(root / rel)
        part_entries.append(_part_json(part, files))
    doc = {
        "schema_version": SCHEMA_VERSION, "catalog_version": CATALOG_VERSION,
        "splits": SPLITS, "parts": part_entries, "assemblies": [a.to_json() for a in assemblies],
    }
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

    @classmethod
    def load(cls, root: Path | str = DEFAULT_ROOT) -> "Catalog":
        root = Path(root)
        path = root / "catalog.json"
        if not path.exists():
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
        return cls(root, doc["schema_version"], doc["catalog_version"], parts, files, assemblies, doc["splits"])

    def part(self, part_id: str) -> PartSpec:
        if part_id not in self.parts:
            raise CatalogError(f"unknown part id {part_id!r}; valid: {', '.join(sorted(self.parts))}")
        return self.parts[part_id]

    def assembly(self, assembly_id: str) -> AssemblySpec:
        if assembly_id not in self.assemblies:
            raise CatalogError(f"unknown assembly {assembly_id!r}; valid: {', '.join(sorted(self.assemblies))}")
        return self.assemblies[assembly_id]

    def mesh_path(self, part_id: str) -> Path:
        return self.root / f"meshes/{self.part(part_id).id}.obj"

    def collision_path(self, part_id: str, index: int) -> Path:
        return self.root / f"collision/{part_id}-{index}.obj"

    def furniture_types(self) -> list[str]:
        return sorted({p.furniture_type for p in self.parts.values()})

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
