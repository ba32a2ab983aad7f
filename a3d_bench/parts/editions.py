"""Catalog editions: which furniture types a catalog version holds, in which tier of each task, and
whether its variants are the listed ones (catalog 1.1.0) or drawn from the types' declared ranges
with a seed (catalog 2.0.0: the published catalog is variant seed 0, `a3d-bench assets build
--variant-seed S` makes fresh variants of the same types and tiers)."""
from __future__ import annotations

from dataclasses import dataclass

from .spec import TASK_CATEGORIES, CatalogError

TIER_NAMES = ("train", "validation", "test")


@dataclass(frozen=True)
class Edition:
    """One catalog version's content plan. `draws` maps a type to its number of drawn variants
    (None: the listed variants); `tiers[task][tier]` lists the task's furniture types per tier."""

    version: str
    schema_version: str
    tiers: dict[str, dict[str, tuple[str, ...]]]
    draws: dict[str, int] | None = None
    default_seed: int | None = None

    def __post_init__(self):
        if sorted(self.tiers) != sorted(TASK_CATEGORIES):
            raise CatalogError(f"catalog {self.version}: tiers for {sorted(self.tiers)}, need {list(TASK_CATEGORIES)}")
        for task, tiers in self.tiers.items():
            unknown = set(tiers) - set(TIER_NAMES)
            if unknown:
                raise CatalogError(f"catalog {self.version} {task}: unknown tier(s) {sorted(unknown)}; "
                                   f"valid: {', '.join(TIER_NAMES)}")
            seen: dict[str, str] = {}
            for tier, types in tiers.items():
                for t in types:
                    if t in seen:
                        raise CatalogError(f"catalog {self.version} {task}: {t} is in both {seen[t]} and {tier}")
                    seen[t] = tier
        for t in self.types():  # a type shared by tasks (drawers: push and pull) is in one tier for all
            if len({self.tier_of(task, t) for task in self.tiers if self.tier_of(task, t)}) > 1:
                raise CatalogError(f"catalog {self.version}: {t} is in different tiers for different tasks")
        if self.draws is not None and set(self.draws) != set(self.types()):
            raise CatalogError(f"catalog {self.version}: draws for {sorted(self.draws)}, types {self.types()}")

    def types(self) -> list[str]:
        return sorted({t for tiers in self.tiers.values() for ts in tiers.values() for t in ts})

    def tier_of(self, task: str, ftype: str) -> str | None:
        return next((tier for tier, ts in self.tiers[task].items() if ftype in ts), None)

    def seed(self, variant_seed: int | None) -> int | None:
        """The variant seed a build uses: the one asked for, else the published one; refused for a
        catalog of listed variants."""
        if self.draws is None:
            if variant_seed is not None:
                drawn = ", ".join(v for v, e in EDITIONS.items() if e.draws is not None)
                raise CatalogError(f"catalog {self.version} is made of listed variants; --variant-seed needs a "
                                   f"catalog that draws its variants: {drawn}")
            return None
        return self.default_seed if variant_seed is None else int(variant_seed)

    def splits(self) -> dict[str, dict[str, list[str]]]:
        """catalog.json's `splits`: task -> tier -> furniture types (in the listed order)."""
        return {task: {tier: list(ts) for tier, ts in tiers.items()} for task, tiers in self.tiers.items()}


CATALOG_1_1 = Edition("1.1.0", "1.0", {
    "screw": {"train": ("desk",), "test": ("square_table", "round_table", "stool", "chair", "lamp")},
    "push": {"train": ("drawer",), "test": ("cabinet", "dresser", "wardrobe")},
    "pull": {"train": ("drawer",), "test": ("cabinet", "dresser", "peg_block", "wardrobe")},
    "pickup": {"train": ("basket",), "test": ("bucket", "box", "cask")},
})

# Benchmark 1.0's catalog: catalog 1.1's test types become validation (benchmark 0.3 was developed
# against them), the test tier is new furniture; box and cask leave pick-up (solid bodies no 80 mm
# hand can pinch). Nightstand, filing cabinet, sideboard and lid box are validation, not test: they
# were shaped while methods ran on them (docs/catalog.md). docs/catalog.md says why each held-out
# type is unseen in a useful way.
CATALOG_2_0 = Edition("2.0.0", "1.1", {
    "screw": {"train": ("desk",), "validation": ("square_table", "round_table", "stool", "chair", "lamp"),
              "test": ("bench", "frame", "cross_foot")},
    "push": {"train": ("drawer",),
             "validation": ("cabinet", "dresser", "wardrobe", "nightstand", "filing_cabinet", "sideboard", "lid_box"),
             "test": ("corner_cabinet", "bookcase", "pantry_pullout")},
    "pull": {"train": ("drawer",),
             "validation": ("cabinet", "dresser", "peg_block", "wardrobe", "nightstand", "filing_cabinet",
                            "sideboard", "lid_box"),
             "test": ("corner_cabinet", "bookcase", "pantry_pullout")},
    "pickup": {"train": ("basket",), "validation": ("bucket", "crate"), "test": ("pan", "planter", "tub")},
}, draws={
    "desk": 10, "square_table": 3, "round_table": 3, "stool": 3, "chair": 3, "lamp": 3,
    "bench": 3, "frame": 4, "cross_foot": 4,
    "drawer": 20, "cabinet": 4, "dresser": 3, "wardrobe": 4, "peg_block": 4,
    "nightstand": 4, "filing_cabinet": 1, "sideboard": 2, "lid_box": 4,
    "corner_cabinet": 10, "bookcase": 7, "pantry_pullout": 8,
    "basket": 20, "bucket": 8, "crate": 8, "pan": 10, "planter": 10, "tub": 10,
}, default_seed=0)

EDITIONS: dict[str, Edition] = {e.version: e for e in (CATALOG_1_1, CATALOG_2_0)}


def get_edition(version: str) -> Edition:
    if version not in EDITIONS:
        raise CatalogError(f"unknown catalog version {version!r}; valid: {', '.join(EDITIONS)}")
    return EDITIONS[version]
