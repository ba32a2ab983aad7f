"""The contact sheet: every catalog part rendered alone by SAPIEN (CPU renderer) and labelled, as one PNG."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from ..parts.catalog import Catalog


def render_parts(catalog: Catalog, part_ids: list[str], size: int = 160) -> list[np.ndarray]:
    """One RGB image (size x size x 3, uint8) per part, rendered in a ManiSkill scene with the
    other parts hidden, on a table wide enough to fill every view (no background wedges)."""
    import gymnasium as gym

    from .part_drop import ENV_ID  # importing it registers the env

    env = gym.make(ENV_ID, part_ids=part_ids, catalog=catalog, camera_size=size, drop_height=0.0,
                   table_margin=6.0, obs_mode="none", render_mode=None, sim_backend="physx_cpu",
                   render_backend="cpu")
    try:
        env.reset(seed=0)
        return [env.unwrapped.render_alone(i) for i in range(len(part_ids))]
    finally:
        env.close()


def contact_sheet(catalog: Catalog, out: Path, size: int = 160, cols: int = 12) -> Path:
    ids = sorted(catalog.parts, key=lambda p: (catalog.parts[p].furniture_type, p))
    images = render_parts(catalog, ids, size)
    label_h = 26
    rows = math.ceil(len(ids) / cols)
    sheet = Image.new("RGB", (cols * size, rows * (size + label_h) + 30), "white")
    draw = ImageDraw.Draw(sheet)
    draw.text((6, 8), f"a3d-bench part catalog {catalog.catalog_version}: {len(ids)} parts, "
                      f"{len(catalog.furniture_types())} furniture types", fill="black")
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
