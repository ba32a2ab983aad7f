"""The contact sheet: every catalog part rendered alone by SAPIEN (CPU renderer) and labelled, as one PNG."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from ..parts.catalog import Catalog


RENDER_BATCH = 64  # parts per scene: SAPIEN's CPU renderer (lavapipe) crashed on one scene of catalog 2.0's 300


def render_parts(catalog: Catalog, part_ids: list[str], size: int = 160) -> list[np.ndarray]:
    """One RGB image (size x size x 3, uint8) per part, rendered in a ManiSkill scene with the
    other parts hidden, on a table wide enough to fill every view (no background wedges); at most
    RENDER_BATCH parts share a scene (a part alone in its view looks the same in any batch)."""
    import gymnasium as gym

    from .part_drop import ENV_ID  # importing it registers the env

    images: list[np.ndarray] = []
    for start in range(0, len(part_ids), RENDER_BATCH):
        batch = part_ids[start:start + RENDER_BATCH]
        env = gym.make(ENV_ID, part_ids=batch, catalog=catalog, camera_size=size, drop_height=0.0,
                       table_margin=6.0, obs_mode="none", render_mode=None, sim_backend="physx_cpu",
                       render_backend="cpu")
        try:
            env.reset(seed=0)
            images += [env.unwrapped.render_alone(i) for i in range(len(batch))]
        finally:
            env.close()
    return images


def tier_parts(catalog: Catalog, tier: str) -> list[str]:
    """The parts of the assemblies in `tier` (train / validation / test) of any task."""
    return sorted({pid for a in catalog.assemblies.values() if catalog.tier(a.id) == tier
                   for pid in (a.base_part, a.operated_part) if pid is not None})


def contact_sheet(catalog: Catalog, out: Path, size: int = 160, cols: int = 12, tier: str | None = None) -> Path:
    """Every part (or those of one tier) rendered and labelled, as one PNG."""
    ids = sorted(tier_parts(catalog, tier) if tier else catalog.parts,
                 key=lambda p: (catalog.parts[p].furniture_type, p))
    if not ids:
        raise ValueError(f"catalog {catalog.catalog_version} has no parts in tier {tier!r}")
    images = render_parts(catalog, ids, size)
    label_h = 26
    rows = math.ceil(len(ids) / cols)
    sheet = Image.new("RGB", (cols * size, rows * (size + label_h) + 30), "white")
    draw = ImageDraw.Draw(sheet)
    types = sorted({catalog.parts[p].furniture_type for p in ids})
    what = f" {tier} tier" if tier else ""
    draw.text((6, 8), f"a3d-bench part catalog {catalog.catalog_version}{what}: {len(ids)} parts, "
                      f"{len(types)} furniture types ({', '.join(types)})", fill="black")
    for i, (pid, img) in enumerate(zip(ids, images)):
        x, y = (i % cols) * size, 30 + (i // cols) * (size + label_h)
        sheet.paste(Image.fromarray(img), (x, y))
        part = catalog.parts[pid]
        draw.text((x + 3, y + size + 1), pid[:26], fill="black")
        draw.text((x + 3, y + size + 12), f"{part.role}  {part.mass:.2f} kg", fill=(90, 90, 90))
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    sheet.save(out)
    return out
